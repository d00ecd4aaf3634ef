# synchrony (rho, entropy, snCSD, l2) and geometry (Hausdorff, DTW score), errors to the truth where known
alignment:
  _target_: lfd.pipeline.AlignmentMetrics
  names: null
  against: demos   # synchrony of each demo on its own normalized parameter with the barycenter (fits the paper's
                   # Table II); "aligned": the method's aligned (e.g. DTW-warped) copies instead
  n_points: 1000   # both resampled to this length first (the LASA recording length); null: keep lengths

# synchrony (rho, entropy, snCSD, l2) and geometry (Hausdorff, DTW score), errors to the truth where known
alignment:
  _target_: lfd.pipeline.AlignmentMetrics
  names: null

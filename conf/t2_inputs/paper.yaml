# T2's inputs as the paper's Table II fits them, per method (conf/t2_method_input/paper/<align>_<resample>.yaml):
#   GMR in arc length   fits on each SS curve resampled uniformly in arc length to 1000 points (resample.n_points)
#   DBA in time         sees the 1000 recorded samples (time resampling to 1000 points: LASA is uniform in time, so
#                       these are the recorded samples to 1e-15)
#   every other method  as t2_inputs=common: 200 points uniform in time, or the SS samples (delta = 0.02)
# No one setting fits all: 1000 points in s breaks DBA s, and 1000 points in t moves DTW-GI t's snCSD by -0.019.

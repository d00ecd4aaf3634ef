# run time per trajectory of DTW, cDTW, FastDTW and SS (paper Table I)
runtime:
  _target_: lfd.pipeline.RunTimes
  deltas: [0.001, 0.01]
  band: 0.1
  fastdtw_radius: 1
  min_seconds: 0.05
  dims: [0]          # the paper's Sec. IV-A times 1-D signals (here the x coordinate); null: the whole path

# Written by python -m tfs_controller.gain_search; dimensionless (see core/gains.py).
coefficients:
  c_pitch: 3.3559
  d_pitch: 4.0
  c_st_knee: 6.9891
  d_st_knee: 0.5938
  c_st_ankle: 1.8467
  d_st_ankle: 0.6731
  c_sw_hip: 1.0627
  d_sw_hip: 0.276
  c_sw_knee: 8.1714
  d_sw_knee: 0.8397
  c_sw_ankle: 4.3886
  d_sw_ankle: 0.3936
search:
  score: 11.999999999999142
  max_score: 12
  robot: nusbip
  terrain: flat
  pattern: x_sym
  v0_mps:
  - 0.5
  - 0.8
  - 1.1
  - 1.35
  duration_s: 8.0
  seed: 0
  generations_run: 28

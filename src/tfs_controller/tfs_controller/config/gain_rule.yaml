# Written by python -m tfs_controller.gain_search; dimensionless (see core/gains.py).
coefficients:
  c_pitch: 2.856
  d_pitch: 1.316
  c_st_knee: 1.7665
  d_st_knee: 0.451
  c_st_ankle: 7.7525
  d_st_ankle: 0.8838
  c_sw_hip: 9.2245
  d_sw_hip: 0.1421
  c_sw_knee: 9.2687
  d_sw_knee: 1.7029
  c_sw_ankle: 10.4266
  d_sw_ankle: 0.0688
search:
  score: 26.261249999998064
  max_score: 33
  robot: nusbip
  cases:
  - x_sym@flat@0.5,0.8,1.1,1.35
  - /tmp/gp/flat_new.yaml@flat@0.5,0.8,1.1
  - /tmp/gp/up_new.yaml@slope:10@0.3,0.5
  - /tmp/gp/down_new.yaml@slope:-10@0.6,0.9
  duration_s: 8.0
  seed: 0
  generations_run: 20

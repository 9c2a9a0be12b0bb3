name: x_sym_up10
source: thesis eq 4.5
robot: nusbip
terrain: slope:10
objective: op1
target_step_length_m: 0.33
target_speed_m_s: 0.45
chromosome:
- 0.277
- -0.087
- 0.022
- -0.008
- -0.0
- -0.397
- -0.118
- -0.024
- -0.017
- -0.006
- 0.457
- 0.2
- -0.038
- -0.077
- -0.046
- -0.036
- 0.0
- 0.05
- 0.44
omega_h_rad_s: 4.36
c_h: -0.125
c_k: 0.3
slope_rad: 0.17453292519943295
R_I: 1.2
R_II: 1.2
posture:
  command: tfs posture x_sym --slope 10 --robot nusbip --c-h=-0.25:0:0.025 --c-k=0.2:0.5:0.1
    --v0s 0.5,0.8 --duration 30 --step-scale 1.2 --min-step-length 0.26 --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/x_sym_up10.yaml
  planned_c_h: -0.036
  planned_c_k: 0.0
  slope_deg: 10.0
  v0_mps:
  - 0.5
  - 0.8
  duration_s: 30.0
  target_speed_m_s: 0.45
  min_step_length_m: 0.26
  robust: false
  mean_speed_mps: 0.3666
  step_length_m: 0.2716
  walking_cells: 21
  cells: 44

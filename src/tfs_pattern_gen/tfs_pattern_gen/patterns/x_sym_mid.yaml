name: x_sym_mid
source: thesis eq 4.5
robot: nusbip
terrain: flat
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
- 0.04360000000000001
- 0.3836800000000001
omega_h_rad_s: 5.0
c_h: 0.0
c_k: 0.4
slope_rad: 0.0
R_I: 1.3
R_II: 1.3
posture:
  command: tfs posture x_sym --slope 0 --robot nusbip --c-h=-0.1:0.1:0.05 --c-k=0.1:0.4:0.1
    --v0s 0.5,0.8 --duration 30 --target-speed 0.72 --step-scale 1.3 --omega-h 5 --converged
    --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/x_sym_mid.yaml
  planned_c_h: -0.036
  planned_c_k: 0.0
  slope_deg: 0.0
  v0_mps:
  - 0.5
  - 0.8
  duration_s: 30.0
  target_speed_m_s: 0.72
  min_step_length_m: null
  converged: true
  robust: true
  mean_speed_mps: 0.7432
  step_length_m: 0.3349
  walking_cells: 5
  cells: 20

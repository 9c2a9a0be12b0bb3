name: slope_up10
source: tfs optimize (GAOFSF op2_walkable, cmaes, seed 1)
command: tfs optimize --robot nusbip --terrain slope:10 --objective op2_walkable --step-length
  0.26 --speed 0.27 --omega-h 3.2623 --optimizer cmaes --pop 150 --gens
  250 --seed 1 --weights op2 --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/slope_up10.yaml
robot: nusbip
terrain: slope:10
objective: op2_walkable
genes:
- A1
- A2
- A3
- A4
- A5
- B1
- B2
- B3
- B4
- B5
- C1
- C2
- C3
- C4
- C5
- c_h
- c_k
- t1
- t2
target_step_length_m: 0.26
target_speed_m_s: 0.27
fitness: 1391.310685705366
objective_value: 8.689314294634064
penalty: 0.0
f:
  f1: 0.1120849212142776
  f2: 0.04985229964359998
  f3: 0.06466363093710462
s:
  s1: 0.0
  s2: 0.0
  s3: 0.0
  s4: 0.0
  s5: 0.0
weights_w:
- 50.0
- 10.0
- 40.0
weights_p:
- 15.0
- 50.0
- 20.0
- 30.0
- 500.0
c_max: 1400.0
step_length_m: 0.2640395922942302
touchdown_error_s: 0.00011507290898093991
chromosome:
- 0.250675
- -0.08925
- 0.032724
- -0.009452
- 0.001655
- -0.353929
- -0.139953
- 0.015145
- -0.012326
- -0.000452
- 0.299144
- 0.085692
- -0.063721
- 0.014415
- -0.066151
- -0.288443
- 0.299304
- 0.00014
- 0.532179
omega_h_rad_s: 3.2623
slope_rad: 0.17453292519943295
c_h: -0.1
c_k: 0.4
posture:
  command: tfs posture slope_up10 --slope 10 --robot nusbip --c-h=-0.3:0.15:0.025
    --c-k=0:0.4:0.1 --v0s 0.3,0.5,0.8 --duration 20 --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/slope_up10.yaml
  planned_c_h: -0.288443
  planned_c_k: 0.299304
  slope_deg: 10.0
  v0_mps:
  - 0.3
  - 0.5
  - 0.8
  duration_s: 20.0
  target_speed_m_s: 0.27
  robust: true
  mean_speed_mps: 0.2015
  step_length_m: 0.1084
  walking_cells: 10
  cells: 95

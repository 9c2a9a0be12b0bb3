# Made when nusbip3d's hips were 0.20 m apart; they are now 0.16 m (robots/nusbip3d.yaml says why),
# where this pattern walks 30 s from 0.8 m/s (41 steps, a one-step cycle; scenario walk_nusbip3d).
# Re-optimised at 0.16 m (the command below, seeds 1-5) the GA's patterns fell within 2-8 steps
# (fitness 1351-1362, penalty 0 but seed 4): the 3D fitness does not yet tell which will walk.
# nusbip3d's GAOFSF 3D pattern (thesis 6.2, table 6.1: Op2 with f1-f4, GA 150 x 250, w = [50, 5, 10, 100],
# p = [15, 80, 20, 30, 800]; f4 counted in HOAP-I's terms, x 0.065, core/fitness_3d.py
# scaled_to_robot_3d), sagittal and frontal genes optimised together, with nusbip3d's hip spacing
# then 0.2 m (0.16 m scores it 1338.95: f4 0.51). Made by
#   tfs optimize --robot nusbip3d --terrain flat --objective op2 --step-length 0.33 --speed 0.45
#     --omega-h 4.36 --optimizer ga --pop 150 --gens 250 --seed 2
#     --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/nusbip3d_op2.yaml
# (12-23 s wall). Targets and omega_h: x_sym's (thesis 4.2). Seed 2 of seeds 1-3: the best fitness
# (all three penalty 0: 1354.3, 1361.2, 1358.7). Genes [D1..D5, A1..A5, B1..B5, C1..C5, c_h, c_k, t1,
# t2] (eq 6.9); frontal eq 6.8 with R = 1, c = 0. `tfs optimize --evaluate nusbip3d_op2` scores the
# stored (6-decimal) genes 1360.56, the run's 1361.22: t2 rounded flips which side of the support
# switch the step's last sample (s = Ts, cycle time t2) falls on, and f1 with it (0.169 -> 0.182 m/s).
name: nusbip3d_op2
source: tfs optimize (GAOFSF op2, ga, seed 2)
command: tfs optimize --robot nusbip3d --terrain flat --objective op2 --step-length
  0.33 --speed 0.45 --omega-h 4.36 --optimizer ga --pop 150 --gens 250 --seed 2 --out
  src/tfs_pattern_gen/tfs_pattern_gen/patterns/nusbip3d_op2.yaml
robot: nusbip3d
terrain: flat
slope_rad: 0.0
objective: op2_3d
weights: null
omega_h_rad_s: 4.36
chromosome:
- 0.145178
- -5.7e-05
- 0.005767
- -0.000452
- 0.001051
- 0.359338
- -0.076348
- 0.023877
- 0.024039
- -0.012791
- -0.399449
- -0.073491
- -0.014859
- -0.010307
- -0.012043
- 0.48067
- 0.100265
- 0.001259
- -0.041621
- -0.008871
- -0.157256
- 0.252117
- 0.148213
- 0.413153
genes:
- D1
- D2
- D3
- D4
- D5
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
target_step_length_m: 0.33
target_speed_m_s: 0.45
fitness: 1361.2215220437924
objective_value: 38.77847795620756
penalty: 0.0
f:
  f1: 0.16918727901811936
  f2: 0.0922635768517219
  f3: 0.02938546103409579
  f4: 0.29563941510702024
s:
  s1: 0.0
  s2: 0.0
  s3: 0.0
  s4: 0.0
  s5: 0.0
frontal_terms:
  f_zmp_y: 0.0
  f_lat_switch: 0.0
weights_w:
- 50.0
- 5.0
- 10.0
- 100
weights_p:
- 15.0
- 80.0
- 20.0
- 30.0
- 800.0
c_max: 1400.0
step_length_m: 0.32565842644840004
touchdown_error_s: -0.0015679481746404544

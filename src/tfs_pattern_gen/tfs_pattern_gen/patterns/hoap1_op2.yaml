# hoap1's GAOFSF 3D pattern (thesis 6.2, table 6.1: Op2 with f1-f4, GA 150 x 250, w = [50, 5, 10, 100],
# p = [15, 80, 20, 30, 800]), sagittal and frontal genes optimised together. Made by
#   tfs optimize --robot hoap1 --terrain flat --objective op2 --step-length 0.095 --speed 0.097
#     --omega-h 3.2 --optimizer ga --pop 150 --gens 250 --seed 1
#     --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/hoap1_op2.yaml
# (12-24 s wall). omega_h 3.2 rad/s as x_hoap; targets: x_hoap's own planned step (0.0953 m on hoap1)
# at speed L omega_h / pi (0.097 m/s). Seed 1 of seeds 1-3: the best fitness with penalty 0 (seed 3
# scored 1359.9 with a 0.065 m step, s4 costing 1.8 points). Genes [D1..D5, A1..A5, B1..B5, C1..C5,
# c_h, c_k, t1, t2] (eq 6.9); frontal eq 6.8 with R = 1, c = 0. `tfs optimize --evaluate hoap1_op2`
# scores it 1358.51 (f4 0.382 N m s against x_hoap's 0.919).
name: hoap1_op2
source: tfs optimize (GAOFSF op2, ga, seed 1)
command: tfs optimize --robot hoap1 --terrain flat --objective op2 --step-length 0.095
  --speed 0.097 --omega-h 3.2 --optimizer ga --pop 150 --gens 250 --seed 1 --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/hoap1_op2.yaml
robot: hoap1
terrain: flat
slope_rad: 0.0
objective: op2_3d
weights: null
omega_h_rad_s: 3.2
chromosome:
- 0.2243
- 0.000968
- 0.02497
- -5.5e-05
- 0.004828
- 0.363248
- -0.070421
- 0.010956
- 0.010279
- 0.003677
- -0.331722
- -0.029355
- 7.8e-05
- -0.005483
- -0.009739
- 0.534532
- 0.101632
- 0.050849
- 0.021402
- 0.000157
- -0.117808
- 0.143239
- 0.238049
- 0.524404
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
target_step_length_m: 0.095
target_speed_m_s: 0.097
fitness: 1358.5078010479665
objective_value: 41.49219895203357
penalty: 0.0
f:
  f1: 0.0618466031836948
  f2: 0.03229431738222019
  f3: 0.0042081555563105635
  f4: 0.38196315650374624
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
step_length_m: 0.09385563501503127
touchdown_error_s: -0.0019839273100190624

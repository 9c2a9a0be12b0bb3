# hoap1_op2 with the project's walkable reading (config/gaofsf.yaml op2_3d_walkable: table 6.1's
# weights on terms in cm/s, mm and ms, plus the sagittal feasibility terms f_land, f_rise and the
# frontal f_zmp_y, f_lat_switch; README "Where we depart from the thesis"). Made by
#   tfs optimize --robot hoap1 --terrain flat --objective op2_walkable --step-length 0.095 --speed 0.097
#     --omega-h 3.2 --optimizer ga --pop 150 --gens 250 --seed 1
#     --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/hoap1_op2_walkable.yaml
# (18-34 s wall). Same targets as hoap1_op2, whose plan lands on a knee bent 0.45 rad beyond c_k
# (f_land 19.7) with the swing foot moving back (s3 11.9 cm/s); this one scores 0 on both.
# `tfs walk --robot hoap1 --pattern hoap1_op2_walkable --duration 20 --mode inproc --v0 0.2` walked
# 20 s (22 steps, 0.139 m/s, 0.12 m steps, a two-step cycle; v0 0.15 likewise; 0.1 and 0.25 fell at
# 2.7-2.8 s); hoap1_op2 fell within 1.1-3.1 s from v0 0.05-0.3 (3D controller of b1383c8).
name: hoap1_op2_walkable
source: tfs optimize (GAOFSF op2_walkable, ga, seed 1)
command: tfs optimize --robot hoap1 --terrain flat --objective op2_walkable --step-length
  0.095 --speed 0.097 --omega-h 3.2 --optimizer ga --pop 150 --gens 250 --seed 1 --out
  src/tfs_pattern_gen/tfs_pattern_gen/patterns/hoap1_op2_walkable.yaml
robot: hoap1
terrain: flat
slope_rad: 0.0
objective: op2_3d_walkable
weights: null
omega_h_rad_s: 3.2
chromosome:
- 0.220901
- 0.002636
- 0.020907
- -0.001075
- 0.002982
- 0.294776
- -0.072289
- 0.015723
- 0.002427
- -0.010173
- -0.452987
- -0.153792
- -0.015933
- -0.007035
- -0.002503
- 0.489897
- 0.253707
- -0.014356
- -0.030668
- 0.009233
- -0.098227
- 0.071683
- 0.25483
- 0.640611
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
fitness: 1221.2987640232227
objective_value: 178.70123597677735
penalty: 0.0
f:
  f1: 2.797648351940743
  f2: 0.011212501355320516
  f3: 0.003330973271941675
  f4: 0.38729446140244156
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
step_length_m: 0.09491055584654633
touchdown_error_s: 0.00019395450123804725

# NUSBIP-I in 3D with strategy 2 (thesis 7.2, fig. 7.8), beyond the thesis: eq 7.3 with its spring,
# tau' = k_p (y_hat - y) + k_d (y_dot_hat - y_dot), y_hat = y_0 + R_y sin(w t) + phi t (eq 7.1 from
# the symmetric touch-down y_0 = -(hip spacing + phi T) / 2, DampingPattern.position_reference).
# nusbip3d_damping's sagittal genes and start; only frontal.damping and the start roll rate differ.
# Found by a random search of 120 settings (R_y 0.025-0.065, phi -0.01-0.05, k_d 150-2500 log,
# k_p 0-3000, start roll rate 0.4-1.1), 30 s each: `.venv/bin/python
# docs/experiments/nusbip3d_kp_search.py nusbip3d_damping 30 < docs/experiments/nusbip3d_kp_grid1.txt`
# (7 of 120 walked 30 s, 3 of them 90 s); its best (R_y 0.0404, phi -0.0088, k_d 189, k_p 649, rate
# 0.690) rounded toward the middle of the range its neighbours walk in. Walks 120 s (169 steps);
# every one-at-a-time neighbour walks 60 s (R_y 0.038/0.042, phi -0.011 .. +0.001, k_d 130/190,
# k_p 520/780, start rate 0.64/0.74); k_p = 0 with the rest unchanged falls within 4 steps.
#   .venv/bin/tfs walk --robot nusbip3d --pattern nusbip3d_damping_kp --v0 0.8 --no-supervisor --duration 60
name: nusbip3d_damping_kp
source: nusbip3d_op2's sagittal genes with a strategy-2 damping frontal with eq 7.3's spring (R_y,
  phi, k_d, k_p, start roll rate) from a random search, docs/experiments/nusbip3d_kp_search.py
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
frontal:
  damping:
    R_y: 0.04
    phi: -0.005
    k_d: 160.0
    k_p: 650.0
start_v0_mps: 0.8
start_hip_roll_rad: 0.0
start_roll_rate_rad_s: 0.69

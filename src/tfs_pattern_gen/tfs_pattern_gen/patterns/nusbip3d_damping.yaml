# NUSBIP-I in 3D with strategy 2 (thesis 7.2, fig. 7.8): a basic damping pattern for the phi agent.
# nusbip3d_op2 (chromosome unchanged) walks 30 s on eq 6.5; with the damping force generator of
# eq 7.3 (k_p = 0) no R_y, k_d, start rate with phi 0 walked more than 28 steps in 30 s (a helper's
# grids, session 21). This one, from 160 random settings (`.venv/bin/python
# docs/experiments/nusbip3d_damping_search.py < docs/experiments/nusbip3d_damping_grid4.txt`,
# 2 of 160 walked the 30 s), walks 45 steps and falls at 32.5 s, "trunk too low": with k_p = 0
# nothing corrects a sideways offset of the hips over the feet, and it grows step by step. It is
# on a knife-edge (R_y +-0.002, start rate +-0.03 or phi +-0.005 alone: 7-15 steps), and its
# phi is 0.02, not 0 (negative phi fell within 3 steps every time).
name: nusbip3d_damping
source: nusbip3d_op2's sagittal genes with a strategy-2 damping frontal (R_y, phi, k_d, start
  roll rate) from a random search, docs/experiments/nusbip3d_damping_search.py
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
    R_y: 0.0424
    phi: 0.02
    k_d: 811.0
start_v0_mps: 0.8
start_hip_roll_rad: 0.0
start_roll_rate_rad_s: 0.724

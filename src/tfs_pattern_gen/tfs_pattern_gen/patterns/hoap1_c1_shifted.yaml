# A basic pattern for the c1 balance agent (thesis 6.3.1) that fails unadjusted after a few dozen
# steps, as the thesis's did after about 15: hoap1_basic (tfs frontal's search) falls after 5 steps
# and c1 +-0.02 cannot hold it (README, 3D walking: balance agents); the searched hoap1_damping and a
# search from (0, 1, 0) walk 300 s and 120 s unadjusted, leaving nothing to learn.
name: hoap1_c1_shifted
source: hoap1_fit's hip-roll reference (eq 6.8, R 1, c 0) in eq 6.11's form, c1 moved
  by -0.04 rad, R1 from continuity (R2 1, c2 0)
robot: hoap1
terrain: flat
omega_h_rad_s: 7.015879
frontal:
  c1: -0.04
  R1: 1.174064
  c2: 0.0
chromosome:
- 0.2298
- -0.0002
- -0.0042
- 0.0003
- 0.0001
- 0.346573
- -0.121009
- 0.053684
- -0.015603
- 0.004863
- -0.373841
- -0.185698
- -0.091113
- -0.012703
- -0.00043
- 0.297057
- 0.234175
- 0.047058
- -0.116909
- -0.086432
- -0.071916
- 0.0
- 0.111923
- 0.260452
start_v0_mps: 0.3
start_hip_roll_rad: 0.0
start_roll_rate_rad_s: 1.307238595535965

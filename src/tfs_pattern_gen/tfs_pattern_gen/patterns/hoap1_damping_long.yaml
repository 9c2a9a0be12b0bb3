name: hoap1_damping_long
source: tfs frontal --strategy damping --robot hoap1 --pattern hoap1_fit --step-scale
  1.2 --v0 0.3 --phi 0 --match-steps 6 --seed 3 --generations 20
robot: hoap1
terrain: flat
omega_h_rad_s: 7.015879
R_I: 1.2
R_II: 1.2
frontal:
  damping:
    R_y: 0.022473
    phi: 0.0
    k_d: 45.096404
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
start_roll_rate_rad_s: 1.490412

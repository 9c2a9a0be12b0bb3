name: hoap1_damping_slow
source: tfs frontal --strategy damping --robot hoap1 --pattern hoap1_fit --omega-h
  5.847 --v0 0.3 --phi 0 --match-steps 6 --seed 3 --generations 20
robot: hoap1
terrain: flat
omega_h_rad_s: 5.847
frontal:
  damping:
    R_y: 0.03165
    phi: 0.0
    k_d: 53.863008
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
- 0.1342976270424149
- 0.31251919228801095
start_v0_mps: 0.3
start_hip_roll_rad: 0.0
start_roll_rate_rad_s: 1.555237

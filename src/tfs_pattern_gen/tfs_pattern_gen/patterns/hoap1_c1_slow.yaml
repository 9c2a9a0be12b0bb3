name: hoap1_c1_slow
source: tfs frontal --robot hoap1 --pattern hoap1_fit --omega-h 5.42 --v0 0.3 --start-roll-rate
  1.2055 --seed 1 --generations 40 --start -0.04 1.17406 0
robot: hoap1
terrain: flat
omega_h_rad_s: 5.42
frontal:
  c1: -0.067717
  R1: 1.265816
  c2: 0.033962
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
- 0.14487790135
- 0.3371401692450185
start_v0_mps: 0.3
start_roll_rate_rad_s: 1.205509149151816

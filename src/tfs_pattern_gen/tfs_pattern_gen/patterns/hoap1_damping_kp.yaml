# HOAP-I, strategy 2 with eq 7.3's spring (beyond the thesis, k_p 200 N m/m; the thesis's k_p is 0):
# hoap1_damping with frontal.damping.k_p added, nothing else changed. Chosen from k_p 0, 25, 50,
# 100, 200, 400 by `tfs walk --robot hoap1 --pattern P --v0 0.3 --no-supervisor --duration 300`
# (session 22): all walk 300 s; the touch-down lateral speed spread over the last 50 steps is 16.1,
# 7.7, 6.5, 3.3, 1.9, 1.4 %. See README, "HOAP-I with the spring".
name: hoap1_damping_kp
source: tfs frontal --strategy damping --robot hoap1 --pattern hoap1_fit --v0 0.3
  --phi 0 --match-steps 6 --seed 1 --generations 20
robot: hoap1
terrain: flat
omega_h_rad_s: 7.015879
frontal:
  damping:
    R_y: 0.025765
    phi: 0.0
    k_d: 32.840493
    k_p: 200.0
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
start_roll_rate_rad_s: 1.367574

# c_h, c_k per slope (thesis 5.3, eqs 5.16-5.17 for this robot), written by tfs sweep slope.
patterns:
  x_sym:
    up:
      range_deg:
      - 3.0
      - 15.0
      c_h:
      - -0.00017361111111111028
      - 0.0045386904761904505
      - -0.04804067460317438
      - 0.1365327380952374
      c_k:
      - 0.0006944444444444434
      - -0.018749999999999965
      - 0.17787698412698372
      - -0.3883928571428557
      residual_c_h: 0.018898223650461368
      residual_c_k: 0.04364357804719838
      samples:
      - slope_deg: 3.0
        c_h: 0.025
        c_k: 0.0
        robust: true
        mean_speed_mps: 0.4643
        walking_cells: 66
      - slope_deg: 5.0
        c_h: 0.0
        c_k: 0.1
        robust: true
        mean_speed_mps: 0.4342
        walking_cells: 55
      - slope_deg: 7.0
        c_h: -0.05
        c_k: 0.2
        robust: true
        mean_speed_mps: 0.4071
        walking_cells: 50
      - slope_deg: 9.0
        c_h: -0.05
        c_k: 0.2
        robust: true
        mean_speed_mps: 0.3769
        walking_cells: 36
      - slope_deg: 11.0
        c_h: -0.075
        c_k: 0.2
        robust: true
        mean_speed_mps: 0.3576
        walking_cells: 28
      - slope_deg: 13.0
        c_h: -0.1
        c_k: 0.3
        robust: true
        mean_speed_mps: 0.3401
        walking_cells: 21
      - slope_deg: 15.0
        c_h: -0.15
        c_k: 0.4
        robust: true
        mean_speed_mps: 0.3256
        walking_cells: 19
      command: tfs sweep slope --from 3 --to 15 --step 2 --pattern x_sym --c-h=-0.3:0.15:0.025
        --c-k=0:0.4:0.1 --v0s 0.5,0.8 --duration 15 --json /tmp/reg/slope_up.json
    down:
      range_deg:
      - -15.0
      - -3.0
      c_h:
      - 8.680555555555855e-05
      - 0.003087797619047701
      - 0.0686631944444451
      - 0.3156622023809536
      c_k:
      - 0.0006944444444444419
      - 0.019047619047618966
      - 0.12430555555555485
      - 0.22023809523809307
      residual_c_h: 0.05786375623578446
      residual_c_k: 0.08451542547285158
      samples:
      - slope_deg: -3.0
        c_h: 0.15
        c_k: 0.0
        robust: true
        mean_speed_mps: 0.4752
        walking_cells: 80
      - slope_deg: -5.0
        c_h: 0.0
        c_k: 0.0
        robust: true
        mean_speed_mps: 0.4709
        walking_cells: 78
      - slope_deg: -7.0
        c_h: -0.025
        c_k: 0.0
        robust: true
        mean_speed_mps: 0.4642
        walking_cells: 75
      - slope_deg: -9.0
        c_h: -0.1
        c_k: 0.2
        robust: true
        mean_speed_mps: 0.4802
        walking_cells: 69
      - slope_deg: -11.0
        c_h: -0.175
        c_k: 0.2
        robust: true
        mean_speed_mps: 0.4579
        walking_cells: 56
      - slope_deg: -13.0
        c_h: -0.275
        c_k: 0.3
        robust: true
        mean_speed_mps: 0.4738
        walking_cells: 40
      - slope_deg: -15.0
        c_h: -0.3
        c_k: 0.3
        robust: true
        mean_speed_mps: 0.484
        walking_cells: 23
      command: tfs sweep slope --from -3 --to -15 --step -2 --pattern x_sym --c-h=-0.3:0.15:0.025
        --c-k=0:0.4:0.1 --v0s 0.5,0.8 --duration 15 --json /tmp/reg/slope_down.json

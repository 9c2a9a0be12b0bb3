# c_h, c_k per slope (thesis 5.3, eqs 5.16-5.17 for this robot), written by tfs sweep slope.
patterns:
  x_sym:
    up:
      range_deg:
      - 5.0
      - 15.0
      c_h:
      - 0.0
      - 0.0035878000000000025
      - -0.050915000000000016
      - -0.13386999999999974
      c_k:
      - 0.0
      - 0.007517399999999997
      - -0.16172899999999998
      - 1.2589499999999998
      residual_c_h: 7.751710408992441e-16
      residual_c_k: 7.791361360319881e-16
      samples:
      - slope_deg: 5.0
        c_h: -0.29875
        c_k: 0.63824
        fitness_m: 3.6482
      - slope_deg: 10.0
        c_h: -0.28424
        c_k: 0.3934
        fitness_m: 2.9735
      - slope_deg: 15.0
        c_h: -0.09034
        c_k: 0.52443
        fitness_m: 2.7423
      command: tfs sweep slope --from 5 --to 15 --step 5 --pattern x_sym --pop 6 --gens
        3 --v0 0.6 --duration 8 --seed 0 --json /tmp/sw/slope_up.json
    down:
      range_deg:
      - -15.0
      - -5.0
      c_h:
      - 0.0
      - -0.0037051999999999996
      - -0.06505199999999998
      - -0.29613
      c_k:
      - 0.0
      - -0.012005000000000002
      - -0.21493900000000002
      - -0.5103000000000004
      residual_c_h: 2.0689077556528787e-16
      residual_c_k: 9.716573172309598e-16
      samples:
      - slope_deg: -5.0
        c_h: -0.0635
        c_k: 0.26427
        fitness_m: 7.1818
      - slope_deg: -10.0
        c_h: -0.01613
        c_k: 0.43859
        fitness_m: 7.6371
      - slope_deg: -15.0
        c_h: -0.15402
        c_k: 0.01266
        fitness_m: 4.309
      command: tfs sweep slope --from -5 --to -15 --step -5 --pattern x_sym --pop
        6 --gens 3 --v0 0.6 --duration 8 --seed 0 --json /tmp/sw/slope_down.json

# x_HOAP: thesis eq 6.9 (section 6.2, HOAP-I, GAOFSF Op2, table 6.1), all 24 genes:
# [D1..D5, A1..A5, B1..B5, C1..C5, c_h, c_k, t1, t2]. D is the hip-roll TFS of eq 6.8
# (R = 1, c = 0: "for symmetrical motions, c is set to be zero").
# omega_h is not printed with eq 6.9; 3.2 rad/s is the frequency of the frontal basic pattern
# found for this robot (section 6.3.1: "omega = 3.2"), used here.
name: x_hoap
source: "thesis eq 6.9"
robot: hoap1
terrain: flat
objective: op2
omega_h_rad_s: 3.2
chromosome: [0.2298, -0.0002, -0.0042, 0.0003, 0.0001,
             0.2336, -0.0639, 0.0095, 0.0035, -0.0021,
             -0.3338, -0.0791, 0.0159, 0.0103, 0.0053,
             0.4676, 0.1932, -0.006, -0.0369, -0.0412,
             0.000, 0.000, 0.001, 0.430]

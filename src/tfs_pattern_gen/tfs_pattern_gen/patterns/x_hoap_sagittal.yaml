# x_HOAP, sagittal part: thesis eq 6.9 (section 6.2, HOAP-I, GAOFSF Op2, table 6.1).
# Eq 6.9 is [D1..D5, A1..A5, B1..B5, C1..C5, c_h, c_k, t1, t2] (24 numbers); the
# frontal D = [0.2298, -0.0002, -0.0042, 0.0003, 0.0001] is dropped here.
# omega_h is not printed with eq 6.9; 3.2 rad/s is the frequency of the frontal
# basic pattern found for this robot (section 6.3.1: "omega = 3.2"), used here.
name: x_hoap_sagittal
source: "thesis eq 6.9 (sagittal genes)"
robot: hoap1
terrain: flat
objective: op2
frontal_D: [0.2298, -0.0002, -0.0042, 0.0003, 0.0001]
omega_h_rad_s: 3.2
chromosome: [0.2336, -0.0639, 0.0095, 0.0035, -0.0021,
             -0.3338, -0.0791, 0.0159, 0.0103, 0.0053,
             0.4676, 0.1932, -0.006, -0.0369, -0.0412,
             0.000, 0.000, 0.001, 0.430]

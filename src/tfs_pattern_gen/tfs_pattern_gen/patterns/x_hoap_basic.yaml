# x_HOAP with the basic frontal pattern of thesis section 6.3.1 (table 6.2): eq 6.11 with
# c1 = 0.15, R1 = 0.675, c2 = 0.003 (R2 from continuity), found by the thesis by trial and
# error for HOAP-I at omega 3.2. Genes: eq 6.9, as x_hoap.yaml.
name: x_hoap_basic
source: "thesis eq 6.9, eq 6.11 with table 6.2"
robot: hoap1
terrain: flat
objective: op2
omega_h_rad_s: 3.2
frontal: {c1: 0.15, R1: 0.675, c2: 0.003}
chromosome: [0.2298, -0.0002, -0.0042, 0.0003, 0.0001,
             0.2336, -0.0639, 0.0095, 0.0035, -0.0021,
             -0.3338, -0.0791, 0.0159, 0.0103, 0.0053,
             0.4676, 0.1932, -0.006, -0.0369, -0.0412,
             0.000, 0.000, 0.001, 0.430]

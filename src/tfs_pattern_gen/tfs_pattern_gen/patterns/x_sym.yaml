# x_sym: dynamically symmetric basic walking pattern, flat terrain, NUSBIP-I.
# Thesis eq 4.5 (section 4.2, GAOFSF code Op1, table 4.2; target 0.33 m at 0.45 m/s);
# values as in reading-notes section 2. Chromosome [A1..A5, B1..B5, C1..C5, c_h, c_k, t1, t2].
name: x_sym
source: "thesis eq 4.5"
robot: nusbip
terrain: flat
objective: op1
omega_h_rad_s: 4.36
chromosome: [0.277, -0.087, 0.022, -0.008, -0.000,
             -0.397, -0.118, -0.024, -0.017, -0.006,
             0.457, 0.200, -0.038, -0.077, -0.046,
             -0.036, 0.000, 0.050, 0.440]
target_step_length_m: 0.33   # section 4.2: "step-length 0.33 m and the average walking speed 0.45 m/s"
target_speed_m_s: 0.45

# x_asym1: dynamically asymmetric basic pattern, Category 1 (uniform velocity, asymmetric end
# posture), flat terrain, NUSBIP-I. Thesis eq 4.6 (section 4.3.1, table 4.3: Op1 with
# a_min = 10, b_min = 6). The extracted text of eq 4.6 is intact: 19 numbers in the order
# [A1..A5, B1..B5, C1..C5, c_h, c_k, t1, t2]. Planned here (tfs_pattern_gen.core.planned_motion,
# omega_h 4.36): step 0.251 m, |x-| 0.087 m against |x+| 0.152 m (the asymmetric end posture
# the thesis states), mean trunk speed 0.32 m/s before X = 0 and 0.34 after (uniform).
name: x_asym1
source: "thesis eq 4.6"
robot: nusbip
terrain: flat
objective: op1
omega_h_rad_s: 4.36
chromosome: [0.262, -0.062, 0.013, -0.005, 0.000,
             -0.388, -0.047, 0.047, 0.004, -0.003,
             0.516, 0.082, -0.055, 0.008, -0.018,
             -0.016, 0.001, 0.07, 0.470]

# x_asym4: dynamically asymmetric basic pattern, Category 2, flat terrain, NUSBIP-I.
# Thesis eq 4.9 (section 4.3.2, table 4.4). The extraction kept 18 numbers; read as
# [A1..A5, B1..B5, C1..C5, c_h, c_k, t1] with t2 lost. Two readings are ours:
# - A2 = -0.074, not +0.074 ("0.2970 .074" lost whatever sign stood between them): every
#   other printed pattern has A2 < 0, and with +0.074 the planned trunk runs backward
#   (-0.37 m/s) in mid-step, which no figure of section 4.3.2 shows;
# - t2 = 0.34 s, the value nearest a symmetric end posture, the Category 2 property: planned
#   here (omega_h 4.36) |x-| 0.150 m and |x+| 0.165 m, step 0.341 m, mean trunk speed
#   0.41 m/s before X = 0 and 0.48 after (less asymmetric than x_asym3, as the thesis says).
name: x_asym4
source: "thesis eq 4.9 (A2 sign and t2 lost in the extraction: chosen, see comments)"
robot: nusbip
terrain: flat
objective: op1
omega_h_rad_s: 4.36
chromosome: [0.297, -0.074, 0.006, 0.009, -0.008,
             -0.474, -0.116, 0.045, 0.030, 0.011,
             0.675, 0.176, -0.065, -0.012, -0.033,
             -0.015, 0.001, 0.050, 0.34]

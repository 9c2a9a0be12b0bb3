# x_asym2: dynamically asymmetric basic pattern, Category 1, flat terrain, NUSBIP-I.
# Thesis eq 4.7 (section 4.3.1, table 4.3). The extraction ran numbers together
# ("0.0500 .0140 .0000 .4680 .102-0.014-0.026"); split at each three-decimal value it gives
# exactly 19 numbers. Planned here (omega_h 4.36): step 0.275 m, |x-| 0.095 m against |x+|
# 0.157 m, mean trunk speed 0.38 m/s before X = 0 and 0.34 after.
name: x_asym2
source: "thesis eq 4.7 (run-together digits split)"
robot: nusbip
terrain: flat
objective: op1
omega_h_rad_s: 4.36
chromosome: [0.255, -0.074, 0.019, -0.003, 0.000,
             -0.379, -0.031, 0.050, 0.014, 0.000,
             0.468, 0.102, -0.014, -0.026, -0.035,
             -0.010, 0.000, 0.062, 0.480]

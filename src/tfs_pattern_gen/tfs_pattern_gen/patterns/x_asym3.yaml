# x_asym3: dynamically asymmetric basic pattern, Category 2 (asymmetric velocity, symmetric end
# posture), flat terrain, NUSBIP-I. Thesis eq 4.8 (section 4.3.2, table 4.4: Op1 f1-f3 with
# V_B1 != V_B2, plus Op2's f5; a_min = 10, b_min = 6).
# The extraction kept 18 of the 19 numbers, in this order once the run-together digits are split
# ("0.0100 .0140 .3820 .1800 .079-0.034" = 0.010 0.014 0.382 0.180 0.079 -0.034); t2 is lost.
# t2 = 0.39 s is chosen from the property the thesis states for the pattern, a symmetric end
# posture (|x-| = |x+|, fig. 4.16(e)): planned here (omega_h 4.36) it gives |x-| 0.163 m and
# |x+| 0.163 m, step 0.327 m, mean trunk speed 0.50 m/s before X = 0 and 0.42 after.
name: x_asym3
source: "thesis eq 4.8 (t2 lost in the extraction: chosen for |x-| = |x+|)"
robot: nusbip
terrain: flat
objective: op1
omega_h_rad_s: 4.36
chromosome: [0.259, -0.05, -0.013, 0.016, -0.007,
             -0.448, -0.173, -0.037, 0.010, 0.014,
             0.382, 0.180, 0.079, -0.034, -0.019,
             -0.021, 0.000, 0.056, 0.39]

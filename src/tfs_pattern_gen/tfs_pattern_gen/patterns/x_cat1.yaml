# x_cat1: the project's own Category 1 basic pattern (thesis 4.3.1, table 4.3: Op1 f1-f3 with the
# equivalent levels a_min = 10, b_min = 6 in s1), flat terrain, NUSBIP-I at x_sym's omega_h, in the
# walkable reading (section asym1_walkable of config/gaofsf.yaml), which adds a third level to s1:
# the end posture | |x+| - |x-| | (eq 3.17) at least 50 mm. Table 4.3's levels alone were met with a
# symmetric end posture (|x-| 0.160, |x+| 0.165 m at 0.33 m, 0.45 m/s), no Category 1 pattern.
# Targets 0.27 m at 0.36 m/s, near what x_asym1 / x_asym2 plan (0.25 / 0.28 m at 0.33 / 0.36 m/s).
# Planned: |x-| 0.108 m, |x+| 0.158 m, mean trunk speed 0.367 m/s before X = 0 and 0.368 after,
# step 0.265 m. Penalty 216: f_land 10.8, the swing knee lands 0.11 rad beyond the 0.25 rad limit
# (no seed met the asymmetry and the landing limit together; it walks nonetheless). Of the seeds
# tried (1-3 at 0.27 / 0.36, 0.30 / 0.40 and 0.25 / 0.33) this is the one that converges to the
# one-step cycle of section 4.3.1 from most initial speeds (`tfs sweep v0 --pattern x_cat1 --from
# 0.2 --to 1.4 --step 0.05 --duration 30`, README); the others walk every v0 without a cycle, or
# (0.25 / 0.33, seed 2) settle in a two-step cycle.
name: x_cat1
source: tfs optimize (GAOFSF op1_walkable, cmaes, seed 1)
command: tfs optimize --robot nusbip --terrain flat --objective op1_walkable --step-length
  0.27 --speed 0.36 --omega-h 4.36 --optimizer cmaes --pop 150 --gens 250 --seed 1
  --weights asym1 --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/x_cat1.yaml
robot: nusbip
terrain: flat
slope_rad: 0.0
objective: op1_walkable
weights: asym1
omega_h_rad_s: 4.36
chromosome:
- 0.358293
- -0.098308
- 0.054369
- -0.014273
- 0.004199
- -0.440405
- -0.182885
- -0.078713
- -0.008398
- -0.001242
- 0.61571
- 0.222242
- -0.019118
- -0.126393
- -0.099459
- -0.086678
- 0.0
- 0.21488
- 0.42814
genes:
- A1
- A2
- A3
- A4
- A5
- B1
- B2
- B3
- B4
- B5
- C1
- C2
- C3
- C4
- C5
- c_h
- c_k
- t1
- t2
target_step_length_m: 0.27
target_speed_m_s: 0.36
fitness: 997.390485444098
objective_value: 186.38341721358967
penalty: 216.22609734231236
f:
  f1: 10.002650086447229
  f2: 6.019052844617219
  f3: 2.616638790294518
s:
  s1: 0.0
  s2: 0.0
  s3: 0.0
  s4: 0.0
  s5: 0.0
weights_w:
- 10.0
- 10.0
- 10.0
weights_p:
- 60.0
- 20.0
- 20.0
- 20.0
- 70.0
c_max: 1400.0
step_length_m: 0.2650065746510803
touchdown_error_s: -0.0049944219476016904

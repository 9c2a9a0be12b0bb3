# x_cat2: the project's own Category 2 basic pattern (thesis 4.3.2, table 4.4: Op1 f1-f3 with
# V_B1 = 0.47 m/s before X = 0 and V_B2 = 0.43 after, plus Op2's f5; a_min = 10, b_min = 6), flat
# terrain, NUSBIP-I at x_sym's omega_h, in the walkable reading (section asym2_walkable of
# config/gaofsf.yaml). Planned: |x-| = |x+| = 0.162 m, mean trunk speed 0.479 m/s before X = 0
# and 0.433 after, step 0.325 m. With V_B1 - V_B2 of 0.1 m/s (0.5 / 0.4) the robot walked every
# v0 to no cycle at all; at 0.04 it converges to the two-step limit cycle of section 4.3.2
# (`tfs sweep v0 --pattern x_cat2 --from 0.2 --to 1.4 --step 0.05 --duration 30`, README).
# `fitness` below is the optimiser's, of its unrounded best; the chromosome as stored (6 decimals)
# scores 1185.86 (`tfs optimize --evaluate x_cat2`): the optimum sits on table 4.4's levels
# (f1 10.02 against a_min 10, f2 6.03 against b_min 6) and the rounding moves f2 to 5.91.
name: x_cat2
source: tfs optimize (GAOFSF op1_walkable, cmaes, seed 1)
command: tfs optimize --robot nusbip --terrain flat --objective op1_walkable --step-length
  0.33 --speed 0.47 --speed-after 0.43 --omega-h 4.36 --optimizer cmaes --pop 150
  --gens 250 --seed 1 --weights asym2 --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/x_cat2.yaml
robot: nusbip
terrain: flat
slope_rad: 0.0
objective: op1_walkable
weights: asym2
omega_h_rad_s: 4.36
chromosome:
- 0.339584
- -0.119497
- 0.059455
- -0.018138
- 0.007744
- -0.325501
- -0.137313
- -0.069795
- -0.023084
- -0.009401
- 0.350679
- 0.267466
- 0.026181
- -0.122557
- -0.041393
- -0.107603
- 0.0
- 0.090817
- 0.484388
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
target_step_length_m: 0.33
target_speed_m_s: 0.47
target_speed_after_m_s: 0.43
fitness: 1196.3286435737475
objective_value: 203.67135642625257
penalty: 0.0
f:
  f1: 10.024029272531864
  f2: 6.031215948442268
  f3: 4.3090436194110175
  f5: 0.0028468022401084703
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
- 10.0
weights_p:
- 60.0
- 20.0
- 20.0
- 20.0
- 70.0
c_max: 1400.0
step_length_m: 0.3250761506953981
touchdown_error_s: 0.004352383532887361

name: slope_down10
source: tfs optimize (GAOFSF op2_walkable, cmaes, seed 2)
command: tfs optimize --robot nusbip --terrain slope:-10 --objective op2_walkable --step-length
  0.35 --speed 0.6 --omega-h 5.3856 --optimizer cmaes --pop 150 --gens
  250 --seed 2 --weights op2_down --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/slope_down10.yaml
robot: nusbip
terrain: slope:-10
slope_rad: -0.17453292519943295
objective: op2_walkable
weights: op2_down
omega_h_rad_s: 5.3856
chromosome:
- 0.351802
- -0.141197
- 0.056166
- -0.017038
- 0.003675
- -0.202987
- 0.008613
- -0.054282
- -0.020766
- -0.001647
- 0.10172
- 0.215925
- 0.149745
- -0.134012
- -0.066721
- -0.082191
- 0.298169
- 0.002036
- 0.385997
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
target_step_length_m: 0.35
target_speed_m_s: 0.6
fitness: 1232.6901756956
objective_value: 167.30982430440008
penalty: 0.0
f:
  f1: 3.242549782723015
  f2: 0.15324181594494563
  f3: 0.07058329497834617
s:
  s1: 0.0
  s2: 0.0
  s3: 0.0
  s4: 0.0
  s5: 0.0
weights_w:
- 50.0
- 20.0
- 30.0
weights_p:
- 15.0
- 80.0
- 20.0
- 30.0
- 800.0
c_max: 1400.0
step_length_m: 0.3538609082411054
touchdown_error_s: 0.004916239951866963

name: slope_down10
source: tfs optimize (GAOFSF op2, cmaes, seed 2)
command: tfs optimize --robot nusbip --terrain slope:-10 --objective op2 --step-length
  0.35 --speed 0.6 --omega-h 5.3856 --push 0.07 --optimizer cmaes --pop 150 --gens
  250 --seed 2 --weights op2_down --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/slope_down10.yaml
robot: nusbip
terrain: slope:-10
slope_rad: -0.17453292519943295
objective: op2
omega_h_rad_s: 5.3856
chromosome:
- 0.353238
- -0.132578
- 0.048939
- -0.014467
- 0.00251
- -0.330761
- -0.042756
- -0.085033
- -0.022054
- -0.002022
- 0.125163
- 0.099309
- 0.136646
- -0.132398
- -0.037212
- 0.000589
- 0.247171
- 0.000551
- 0.33357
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
fitness: 1383.5441805171527
objective_value: 16.455819482847364
penalty: 0.0
f:
  f1: 0.22368923136413346
  f2: 0.15294821994850394
  f3: 0.0737464505223538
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
step_length_m: 0.35489752915088935
touchdown_error_s: 0.0001993685653498556

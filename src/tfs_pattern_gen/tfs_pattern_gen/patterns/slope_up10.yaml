name: slope_up10
source: tfs optimize (GAOFSF op2, cmaes, seed 1)
command: tfs optimize --robot nusbip --terrain slope:10 --objective op2 --step-length
  0.26 --speed 0.27 --omega-h 3.2623 --push 0.07 --optimizer cmaes --pop 150 --gens
  250 --seed 1 --weights op2 --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/slope_up10.yaml
robot: nusbip
terrain: slope:10
slope_rad: 0.17453292519943295
objective: op2
omega_h_rad_s: 3.2623
chromosome:
- 0.173634
- 0.017466
- -0.041251
- 0.018434
- -0.00317
- -0.599989
- -0.284528
- -0.009241
- -0.025418
- -0.005549
- 0.753842
- 0.007158
- -0.147092
- 0.081438
- -0.099959
- 0.067522
- 0.29885
- 6.8e-05
- 0.386895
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
target_step_length_m: 0.26
target_speed_m_s: 0.27
fitness: 1341.0185832031727
objective_value: 58.98141679682725
penalty: 0.0
f:
  f1: 1.0948022650504148
  f2: 0.19867010018634895
  f3: 0.05636506356107552
s:
  s1: 0.0
  s2: 0.0
  s3: 0.0
  s4: 0.0
  s5: 0.0
weights_w:
- 50.0
- 10.0
- 40.0
weights_p:
- 15.0
- 50.0
- 20.0
- 30.0
- 500.0
c_max: 1400.0
step_length_m: 0.26335814201558566
touchdown_error_s: 0.002528012754527631

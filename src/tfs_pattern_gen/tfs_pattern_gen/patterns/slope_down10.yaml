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
- 0.522167
- -0.167985
- 0.094381
- -0.024425
- 0.010855
- -0.574719
- -0.030853
- 0.043752
- 0.038636
- 0.015043
- 0.782935
- 0.040946
- -0.13999
- -0.024063
- -0.071846
- 0.087778
- 0.298824
- 0.174996
- 0.327027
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
fitness: 1334.7255280940967
objective_value: 65.2744719059033
penalty: 0.0
f:
  f1: 1.0997799235363825
  f2: 0.3441398840383415
  f3: 0.11342260161057818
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
step_length_m: 0.35471305367103134
touchdown_error_s: -0.0047319092681358255

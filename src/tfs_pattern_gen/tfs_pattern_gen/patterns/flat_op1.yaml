name: flat_op1
source: tfs optimize (GAOFSF op1_walkable, cmaes, seed 1)
command: tfs optimize --robot nusbip --terrain flat --objective op1_walkable --step-length
  0.33 --speed 0.45 --omega-h 4.36 --optimizer cmaes --pop 150 --gens
  250 --seed 1 --out src/tfs_pattern_gen/tfs_pattern_gen/patterns/flat_op1.yaml
robot: nusbip
terrain: flat
slope_rad: 0.0
objective: op1_walkable
omega_h_rad_s: 4.36
chromosome:
- 0.317612
- -0.117344
- 0.046087
- -0.014291
- 0.003182
- -0.348824
- -0.135537
- -0.031575
- 0.009822
- 0.0058
- 0.38344
- 0.290682
- -0.024155
- -0.144379
- -0.059887
- -0.054024
- 0.0
- 0.095056
- 0.424531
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
target_speed_m_s: 0.45
fitness: 1395.586207382002
objective_value: 4.413792617998113
penalty: 0.0
f:
  f1: 0.0004505574540640822
  f2: 0.0014623565702006625
  f3: 0.43946634777554655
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
step_length_m: 0.3250317324016813
touchdown_error_s: 0.004977959889337025

# Thesis 5.3.1, undulating terrain 1: walking up 0 -> 10 -> 5 -> 15 degrees (x_sym, slope
# adaptation by the supervisor: slope sensed at touch-down, eq 5.18; c_h, c_k from the regressions).
name: undulating_1
launch: walk.launch.yaml
robot: nusbip
terrain: "profile:0@0,10@2.0,5@4.0,15@6.0"
pattern: x_sym
v0_mps: 0.8
duration_s: 40.0

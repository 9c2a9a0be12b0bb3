# Thesis 5.3.1, undulating terrain 2: 15 -> 10 -> 15 -> 0 degrees. The thesis starts on the
# 15 degree slope; here the robot starts on a short flat run (x_sym's start state is flat ground).
name: undulating_2
launch: walk.launch.yaml
robot: nusbip
terrain: "profile:0@0,15@1.2,10@3.0,15@5.0,0@7.0"
pattern: x_sym
v0_mps: 0.8
duration_s: 40.0

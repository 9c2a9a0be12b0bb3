# Thesis 5.3.1, undulating terrain 3: walking down 0 -> -10 -> -15 -> -5 -> -10 -> 0 degrees.
name: undulating_3
launch: walk.launch.yaml
robot: nusbip
terrain: "profile:0@0,-10@2.0,-15@4.0,-5@6.0,-10@8.0,0@10.0"
pattern: x_sym
v0_mps: 0.8
duration_s: 40.0

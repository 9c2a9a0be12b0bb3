# The main job: x_sym on flat ground, started at a right touch-down at 0.8 m/s (thesis 4.2).
name: walk
launch: walk.launch.yaml
robot: nusbip
terrain: flat
pattern: x_sym
v0_mps: 0.8
duration_s: 20.0
pushes: []

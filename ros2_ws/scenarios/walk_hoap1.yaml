# HOAP-I in 3D (thesis ch. 6; issue #12): hoap1's own pattern on flat ground, started at a right
# touch-down at 0.3 m/s with the trunk at the midline rolling toward the stance foot at the
# robot's natural rate (1.307 rad/s here; the thesis's HOAP-I start: 1.32 rad/s, 6.3.1).
name: walk_hoap1
launch: walk.launch.yaml
robot: hoap1
terrain: flat
pattern: hoap1_fit
v0_mps: 0.3
start_hip_roll_rad: 0.0
start_roll_rate_rad_s: 1.307
duration_s: 30.0
pushes: []

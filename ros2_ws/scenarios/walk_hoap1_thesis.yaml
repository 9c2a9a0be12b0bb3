# The thesis's own 3D pattern x_HOAP (eq 6.9) on hoap1 with the thesis's start (hip roll 0,
# roll rate 1.32 rad/s, 6.3.1) and no frontal adjustment: the baseline of thesis 6.2.1 ("about 15
# steps, the failure mainly from the frontal plane"). README, 3D walking, says how far it gets here.
name: walk_hoap1_thesis
launch: walk.launch.yaml
robot: hoap1
terrain: flat
pattern: x_hoap
v0_mps: 0.1
start_hip_roll_rad: 0.0
start_roll_rate_rad_s: 1.32
duration_s: 30.0
pushes: []

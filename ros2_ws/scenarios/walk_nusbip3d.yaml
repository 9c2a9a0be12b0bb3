# NUSBIP-I in 3D (thesis 7.2, fig. 7.8; issue #12): its GAOFSF 3D pattern (Op2, table 6.1) from a
# right touch-down at 0.8 m/s, lateral start at the robot's natural roll rate (0.62 rad/s).
name: walk_nusbip3d
launch: walk.launch.yaml
robot: nusbip3d
terrain: flat
pattern: nusbip3d_op2
v0_mps: 0.8
start_hip_roll_rad: 0.0
start_roll_rate_rad_s: 0.62
duration_s: 30.0
pushes: []

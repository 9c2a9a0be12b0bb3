# Variable-speed 3D walking, strategy 2 (thesis 7.3, first demonstration; issue #14): the step
# length up 20 % at fixed stride frequency, each basic pattern with its own phi agent (learning
# off). The thesis: +20 % at omega 4 rad/s; here hoap1_damping (R 1) -> hoap1_damping_long (R 1.2)
# at 7.016 rad/s, at the 10th step.
# `tfs walk vspeed_phi_step_length`; `--no-agent`: both basic patterns unadjusted.
name: vspeed_phi_step_length
launch: walk.launch.yaml
robot: hoap1
terrain: flat
pattern: hoap1_damping
v0_mps: 0.3
supervisor: false
agent: balance
heading_gain: 0.5
duration_s: 60.0
speed_stages:
  - {at_step: 10, pattern: hoap1_damping_long}

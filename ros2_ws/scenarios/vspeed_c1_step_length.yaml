# Variable-speed 3D walking, strategy 1 (thesis 6.4, second demonstration; issue #14): a step-length
# change at fixed stride frequency, each basic pattern with its own c1 agent (learning off). The
# thesis: R 0.77 -> 0.6 (x 0.78) at omega 4.14 rad/s, from the first demonstration's final pattern;
# here hoap1_c1_shifted (R 1) -> hoap1_c1_short (R 0.78) at 7.016 rad/s, at the 10th step.
# `tfs walk vspeed_c1_step_length`; `--no-agent`: both basic patterns unadjusted.
name: vspeed_c1_step_length
launch: walk.launch.yaml
robot: hoap1
terrain: flat
pattern: hoap1_c1_shifted
v0_mps: 0.3
supervisor: false
agent: balance
heading_gain: 0.5
duration_s: 60.0
speed_stages:
  - {at_step: 10, pattern: hoap1_c1_short}

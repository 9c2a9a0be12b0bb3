# Variable-speed 3D walking, strategy 2 (thesis 7.3, second demonstration; issue #14): the stride
# frequency up and then down, each basic pattern with its own phi agent (learning off). The
# thesis: omega 4 -> 4.8 -> 3.4 rad/s (x 1.2, then x 0.71); here the same ratios ending the rise
# at hoap1_fit's 7.016 rad/s (above it the sagittal pattern does not hold): hoap1_damping_slow
# (5.847) -> hoap1_damping (7.016) at the 10th step -> hoap1_damping_slower (4.97) at the 30th.
# `tfs walk vspeed_phi_frequency`; `--no-agent`: the three basic patterns unadjusted.
name: vspeed_phi_frequency
launch: walk.launch.yaml
robot: hoap1
terrain: flat
pattern: hoap1_damping_slow
v0_mps: 0.3
supervisor: false
agent: balance
heading_gain: 0.5
duration_s: 60.0
speed_stages:
  - {at_step: 10, pattern: hoap1_damping}
  - {at_step: 30, pattern: hoap1_damping_slower}

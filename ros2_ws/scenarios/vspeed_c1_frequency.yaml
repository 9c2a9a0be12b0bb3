# Variable-speed 3D walking, strategy 1 (thesis 6.4, first demonstration; issue #14): a stride-
# frequency change at the 6th step with the step length fixed, each basic pattern with its own c1
# agent (one CMAC per basic pattern, learning off). The thesis: omega 3.2 -> 4.14 rad/s (x 1.29) on
# its HOAP-I; here the same ratio on hoap1's own pattern, ending at hoap1_fit's 7.016 rad/s (above it
# the sagittal pattern does not hold): hoap1_c1_slow (5.42 rad/s) -> hoap1_c1_shifted.
# `tfs walk vspeed_c1_frequency`; `--no-agent`: both basic patterns unadjusted.
name: vspeed_c1_frequency
launch: walk.launch.yaml
robot: hoap1
terrain: flat
pattern: hoap1_c1_slow
v0_mps: 0.3
supervisor: false
agent: balance
heading_gain: 0.5
duration_s: 60.0
speed_stages:
  - {at_step: 6, pattern: hoap1_c1_shifted}

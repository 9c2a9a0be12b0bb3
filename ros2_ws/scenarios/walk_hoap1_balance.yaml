# HOAP-I in 3D with the frontal balance agent of strategy 2 (thesis 7.1-7.2; issue #14): the damping
# pattern hoap1_damping, its shipped phi policy choosing phi at each touch-down, learning off.
# `tfs walk walk_hoap1_balance [--mode graph]`; `--no-agent` gives the baseline (phi 0 every step).
# With the controller's heading hold (heading_gain 0.5; `--heading-gain 0` for eq 6.7 alone, whose
# heading wanders +-30 deg over 300 s and the lateral motion with it: README, 3D walking).
name: walk_hoap1_balance
launch: walk.launch.yaml
robot: hoap1
terrain: flat
pattern: hoap1_damping
v0_mps: 0.3
supervisor: false
agent: balance
heading_gain: 0.5
duration_s: 60.0
pushes: []

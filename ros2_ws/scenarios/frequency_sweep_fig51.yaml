# Thesis fig. 5.1: instantaneous stride-frequency transitions from the lowest permissible
# omega_h to the highest and back (flat, x_sym; table 5.1: 3 -> 5.1 rad/s). t1, t2 follow
# as fractions of Ts (TfsPattern). Values: the thesis's; see `tfs sweep omega` for this robot's range.
name: frequency_sweep_fig51
launch: walk.launch.yaml
robot: nusbip
terrain: flat
pattern: x_sym
v0_mps: 0.8
duration_s: 30.0
parameter_changes:
  - {t_s: 3.0, node: /tfs_pattern_gen, name: omega_h_rad_s, value: 3.0}
  - {t_s: 12.0, node: /tfs_pattern_gen, name: omega_h_rad_s, value: 5.1}
  - {t_s: 21.0, node: /tfs_pattern_gen, name: omega_h_rad_s, value: 3.0}

# Issue 17, the fast end of the flat speed range: x_sym walking at its own 0.45 m/s turns into
# x_sym_fast's gait (patterns/x_sym_fast.yaml: omega_h 6.0, R 1.3, c_h -0.025, c_k 0.25, found by
# `tfs posture x_sym --slope 0 --omega-h 6 --step-scale 1.3 ... --converged`) by four online parameter
# changes at one instant, as a user sets them with `tfs param set /tfs_pattern_gen ...`.
name: fast_walk
launch: walk.launch.yaml
robot: nusbip
terrain: flat
pattern: x_sym
v0_mps: 0.8
duration_s: 30.0
parameter_changes:
  - {t_s: 6.0, node: /tfs_pattern_gen, name: omega_h_rad_s, value: 6.0}
  - {t_s: 6.0, node: /tfs_pattern_gen, name: R_I, value: 1.3}
  - {t_s: 6.0, node: /tfs_pattern_gen, name: R_II, value: 1.3}
  - {t_s: 6.0, node: /tfs_pattern_gen, name: c_h_rad, value: -0.025}
  - {t_s: 6.0, node: /tfs_pattern_gen, name: c_k_rad, value: 0.25}

# Thesis 5.2.3, variable step-length walking, as printed: R_I = R_II 1.0 -> 0.8 -> 0.65 -> 0.5
# (method 1, at touch-down), a 30 N push for 0.5 s, R 1.3, then five steps fixed at 0.3 m
# (method 2: look-up table eqs 5.7-5.15) until R_I = R_II, then R 1.1.
name: step_length_523
launch: walk.launch.yaml
robot: nusbip
terrain: flat
pattern: x_sym
v0_mps: 0.8
duration_s: 34.0
pushes:
  - {start_s: 16.0, end_s: 16.5, force_n: 30.0}
parameter_changes:
  # method 1 at touch-down (5.2.2's second instant): at X = 0 the scale jump throws the swing foot
  # down (premature landings after R 0.8 / 1.3 here); R_I' at touch-down, R_II' (table) at X = 0.
  - {t_s: 0.0, node: /tfs_supervisor, name: step_scale_at, value: touchdown}
  - {t_s: 4.0, node: /tfs_supervisor, name: step_scale, value: 0.8}
  - {t_s: 8.0, node: /tfs_supervisor, name: step_scale, value: 0.65}
  - {t_s: 12.0, node: /tfs_supervisor, name: step_scale, value: 0.5}
  - {t_s: 17.0, node: /tfs_supervisor, name: step_scale, value: 1.3}
  - {t_s: 20.0, node: /tfs_supervisor, name: fixed_steps, value: 5}
  - {t_s: 20.0, node: /tfs_supervisor, name: step_length_m, value: 0.3}
  - {t_s: 21.0, node: /tfs_supervisor, name: step_scale, value: 1.1}  # waits for the fixed steps to end

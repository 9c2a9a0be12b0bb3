# Thesis 5.2.3 within this robot's range: R 0.5 does not walk here (with the gains of
# config/gain_rule.yaml as of this change, step_length_523 "walks through" R 0.5 only by shuffling:
# steps of -0.06..0.17 m that the fall criteria do not catch), so 1.0 -> 0.8 -> 0.65 -> 0.6
# (method 1, at touch-down), a 30 N push for 0.5 s, R 1.3, five steps fixed at 0.3 m (method 2), then R 1.1.
name: step_length_523_nusbip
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
  - {t_s: 12.0, node: /tfs_supervisor, name: step_scale, value: 0.6}
  - {t_s: 17.0, node: /tfs_supervisor, name: step_scale, value: 1.3}
  - {t_s: 20.0, node: /tfs_supervisor, name: fixed_steps, value: 5}
  - {t_s: 20.0, node: /tfs_supervisor, name: step_length_m, value: 0.3}
  - {t_s: 21.0, node: /tfs_supervisor, name: step_scale, value: 1.1}  # waits for the fixed steps to end

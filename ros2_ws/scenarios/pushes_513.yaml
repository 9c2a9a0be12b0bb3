# Thesis 5.1.3: six pushes on the trunk while x_sym walks on flat ground. Without the stride agent
# the robot falls (here at 14.3 s, during the -40 N push); the thesis's agent walks through all
# six. With a stride policy: `tfs walk pushes_513 --agent stride --policy FILE` (tfs train stride
# makes one; none is shipped yet: none trained here meets the learning tasks, issue 13).
name: pushes_513
launch: walk.launch.yaml
robot: nusbip
terrain: flat
pattern: x_sym
v0_mps: 0.8
duration_s: 25.0
pushes:
  - {start_s: 2.0, end_s: 5.0, force_n: 20.0}
  - {start_s: 6.0, end_s: 6.8, force_n: 40.0}
  - {start_s: 9.0, end_s: 9.25, force_n: 60.0}
  - {start_s: 11.2, end_s: 11.6, force_n: -20.0}
  - {start_s: 13.7, end_s: 14.1, force_n: -40.0}
  - {start_s: 16.0, end_s: 16.3, force_n: -60.0}

# The main job for now: stand 10 s on flat ground, recorded.
name: stand
launch: stand.launch.yaml
robot: nusbip
terrain: flat
duration_s: 10.0
pushes: []

# The standing graph: recorder, bridge, standing controller.
# ROS 2 YAML launch format (a full ROS install can `ros2 launch` it); the
# project's own `tfs launch` reads the same file without the launch package.
launch:
  - arg: {name: robot, default: nusbip}
  - arg: {name: terrain, default: flat}
  - arg: {name: duration_s, default: "0.0"}
  - arg: {name: pushes, default: ""}
  - arg: {name: bag_dir, default: ""}
  - arg: {name: scenario, default: stand}
  # the bridge waits this long (wall time) for the recorder to subscribe
  - arg: {name: start_wait_s, default: "10.0"}

  - node:
      pkg: mujoco_bridge
      exec: recorder
      name: recorder
      on_exit: shutdown  # the run ends when it exits
      param:
        - {from: "$(dirname)/../config/recorder.yaml"}
        - {name: bag_dir, value: "$(var bag_dir)"}
        - {name: scenario, value: "$(var scenario)"}
        - {name: robot, value: "$(var robot)"}  # /robot_description and /tf

  - node:
      pkg: mujoco_bridge
      exec: mujoco_bridge
      name: mujoco_bridge
      on_exit: shutdown  # the run ends when it exits
      param:
        - {from: "$(dirname)/../config/mujoco_bridge.yaml"}
        - {name: robot, value: "$(var robot)"}
        - {name: terrain, value: "$(var terrain)"}
        - {name: duration_s, value: "$(var duration_s)"}
        - {name: pushes, value: "$(var pushes)"}
        - {name: start_wait_s, value: "$(var start_wait_s)"}

  - node:
      pkg: tfs_controller
      exec: tfs_controller
      name: tfs_controller
      on_exit: shutdown  # the run ends when it exits
      param:
        - {from: "$(dirname)/../config/tfs_controller.yaml"}
        - {name: robot, value: "$(var robot)"}

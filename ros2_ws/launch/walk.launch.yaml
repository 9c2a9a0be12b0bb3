# The walking graph: recorder, pattern generator, walking controller, supervisor, bridge.
# ROS 2 YAML launch format; `tfs launch walk` / `tfs walk --mode graph` read it.
# initial_qpos / initial_qvel (the start state: a right touch-down at v0) are
# computed by tfs from the pattern (tfs_controller.episode.initial_state).
launch:
  - arg: {name: robot, default: nusbip}
  - arg: {name: terrain, default: flat}
  - arg: {name: pattern, default: x_sym}
  - arg: {name: duration_s, default: "0.0"}
  - arg: {name: pushes, default: ""}
  - arg: {name: bag_dir, default: ""}
  - arg: {name: scenario, default: walk}
  # the bridge waits this long (wall time) for the recorder to subscribe
  - arg: {name: start_wait_s, default: "10.0"}
  # 3D: wall time the controller holds a tick after a touch-down for the step's pattern (a balance
  # agent's decision; tfs walk --agent balance sets it); 0: no wait
  - arg: {name: decision_wait_s, default: "0.0"}
  # wall time the controller holds the tick after a gait event for the supervisor's decision (its
  # acknowledgement, and the pattern of an accepted change), as in process; without the supervisor
  # (--no-supervisor, a scenario's supervisor: false) tfs sets 0
  - arg: {name: supervisor_wait_s, default: "0.08"}
  # planar: the controller's stride sensing (the push-force estimate and the step's constraints on
  # each touch-down's /gait_events, for /tfs_stride_agent; tfs walk --agent stride sets it)
  - arg: {name: stride_sensing, default: "false"}
  # planar, with stride_sensing: the push stiffness reflex (beyond the thesis; tfs walk --push-stiffness)
  - arg: {name: push_stiffness, default: "false"}
  # planar, with stride_sensing: the push posture from this basic pattern's regressions ("" off; tfs walk --push-posture)
  - arg: {name: push_posture, default: ""}
  # 3D: the controller's heading hold (swing hip yaw per rad of heading error; 0: eq 6.7)
  - arg: {name: heading_gain, default: "0.0"}
  # topics the bridge waits for a publisher of before tick 0, and then for the recorder to
  # subscribe to: the pattern generator's (it starts later than the bridge; a recorder that found
  # /tfs_pattern after the first steps had only the newest of its latched patterns) and a
  # learner's, once it is connected
  - arg: {name: wait_for_topics, default: "/tfs_pattern"}
  - arg: {name: initial_qpos}
  - arg: {name: initial_qvel}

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
      pkg: tfs_pattern_gen
      exec: tfs_pattern_gen
      name: tfs_pattern_gen
      param:
        - {from: "$(dirname)/../config/tfs_pattern_gen.yaml"}
        - {name: pattern, value: "$(var pattern)"}

  - node:
      pkg: tfs_controller
      exec: tfs_controller
      name: tfs_controller
      on_exit: shutdown  # the run ends when it exits
      param:
        - {from: "$(dirname)/../config/tfs_controller.yaml"}
        - {name: robot, value: "$(var robot)"}
        - {name: mode, value: walk}
        - {name: decision_wait_s, value: "$(var decision_wait_s)"}
        - {name: stride_sensing, value: "$(var stride_sensing)"}
        - {name: push_stiffness, value: "$(var push_stiffness)"}
        - {name: push_posture, value: "$(var push_posture)"}
        - {name: supervisor_wait_s, value: "$(var supervisor_wait_s)"}
        - {name: heading_gain, value: "$(var heading_gain)"}

  - node:
      pkg: tfs_controller
      exec: tfs_supervisor
      name: tfs_supervisor
      param:
        - {name: robot, value: "$(var robot)"}
        - {name: pattern, value: "$(var pattern)"}
        - {name: use_sim_time, value: "true"}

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
        - {name: wait_for_topics, value: "$(var wait_for_topics)"}
        - {name: initial_qpos, value: "$(var initial_qpos)"}
        - {name: initial_qvel, value: "$(var initial_qvel)"}

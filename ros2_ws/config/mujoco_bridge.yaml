mujoco_bridge:
  ros__parameters:
    control_rate_hz: 1000.0
    physics_timestep_s: 0.0005
    mode: lockstep
    lockstep_deadline_s: 0.1
    ground_truth_decimation: 1
    start_wait_s: 10.0

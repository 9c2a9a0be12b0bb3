# Standing gains: 0 means "derive from the robot file" (StandingGains.for_robot).
tfs_controller:
  ros__parameters:
    use_sim_time: true
    kp_hip_nm_rad: 0.0
    kp_knee_nm_rad: 0.0
    kp_ankle_nm_rad: 0.0
    kd_hip_nm_s_rad: 0.0
    kd_knee_nm_s_rad: 0.0
    kd_ankle_nm_s_rad: 0.0
    kp_pitch_nm_rad: 0.0
    kd_pitch_nm_s_rad: 0.0

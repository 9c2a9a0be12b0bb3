# Walking gains default to the robot file's, else the gain rule (tfs_controller.core.gains).
tfs_controller:
  ros__parameters:
    use_sim_time: true

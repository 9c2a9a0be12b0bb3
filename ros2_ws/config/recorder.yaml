recorder:
  ros__parameters:
    use_sim_time: true
    flush_period_s: 0.5

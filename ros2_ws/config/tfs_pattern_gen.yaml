# Online parameters start from the pattern file's values; set them here to override.
tfs_pattern_gen:
  ros__parameters:
    use_sim_time: true

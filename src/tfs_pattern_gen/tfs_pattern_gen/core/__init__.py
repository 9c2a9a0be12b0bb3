"""Pure-Python core of tfs_pattern_gen: no rclpy imports."""

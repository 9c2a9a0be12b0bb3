"""Pure-Python core of tfs_learning: no rclpy imports."""

"""Pure-Python core of tfs_controller: no rclpy imports."""

"""Pure-Python core of mujoco_bridge: no rclpy imports."""

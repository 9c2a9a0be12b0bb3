"""rosbag2 (MCAP) recording, reading and crash recovery; pure Python, no rclpy."""

from __future__ import annotations

from mujoco_bridge.bag.reader import BagError, bag_info, format_info, open_messages
from mujoco_bridge.bag.recover import RecoverResult, recover_bag
from mujoco_bridge.bag.writer import BagWriter, qos_yaml

__all__ = [
    "BagError",
    "BagWriter",
    "RecoverResult",
    "bag_info",
    "format_info",
    "open_messages",
    "qos_yaml",
    "recover_bag",
]

"""Process environment every project process starts with (no rclpy import)."""

from __future__ import annotations

import os
from collections.abc import MutableMapping

LOCAL_DISCOVERY = "LOCALHOST"


def ensure_local_dds(env: MutableMapping[str, str] | None = None) -> MutableMapping[str, str]:
    """Keep DDS discovery on loopback unless the caller chose otherwise.

    Must run before rclpy.init(): the RMW reads the variable when the context starts.
    """
    target = os.environ if env is None else env
    target.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", LOCAL_DISCOVERY)
    return target

"""Attitude from the IMU's orientation estimate."""

from __future__ import annotations

import math


def pitch_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Pitch (rotation about +y, rad) of a unit quaternion, ZYX convention."""
    s = 2.0 * (w * y - z * x)
    return math.asin(max(-1.0, min(1.0, s)))


def roll_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Roll (rotation about +x, rad) of a unit quaternion, ZYX convention."""
    return math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Yaw (rotation about +z, rad, in (-pi, pi]) of a unit quaternion, ZYX convention."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))

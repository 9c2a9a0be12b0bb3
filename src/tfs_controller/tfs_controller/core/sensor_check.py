"""Validation of the sensor messages a controller tick is built from (no rclpy).

A malformed message (wrong joint names or count, unequal array lengths, a NaN,
a quaternion that is no rotation) is dropped whole and its reason counted, as
the bridge does with malformed commands (mujoco_bridge.core.commands): the tick
waits for a good copy (lockstep re-sends it) instead of feeding NaN or a
misaligned joint vector into the control law.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from typing import Any

import numpy as np

UNIT_QUATERNION_TOLERANCE = 0.01  # |q| of a rotation; the bridge sends MuJoCo's, normalised to ~1e-15


def _finite(values: Sequence[float]) -> bool:
    # One sum instead of a test per value (this runs three times a tick): NaN and inf carry
    # through it; so does an overflow, and values near 1e308 are no sensor reading either.
    return math.isfinite(sum(values))


class SensorValidator:
    """Counts, by ``<kind>_<reason>``, the messages it refuses."""

    def __init__(self, joint_names: Sequence[str], contact_names: Sequence[str]) -> None:
        self.joint_names = tuple(joint_names)
        self.contact_names = tuple(contact_names)
        self.rejected: Counter[str] = Counter()

    def joints(self, names: Sequence[str], position: Sequence[float], velocity: Sequence[float],
               *more: Sequence[float]) -> bool:
        """/joint_states: every joint, in the bridge's order, with a finite position and velocity (and
        the ``more`` arrays a reader needs, e.g. the efforts)."""
        return self._count("joints", self._named(names, self.joint_names, position, velocity, *more))

    def contacts(self, names: Sequence[str], position: Sequence[float]) -> bool:
        """/foot_contacts: every contact point's switch (position, 0 or 1)."""
        return self._count("contacts", self._named(names, self.contact_names, position))

    def imu(self, orientation_xyzw: Sequence[float], angular_velocity: Sequence[float]) -> bool:
        """/imu: a finite unit quaternion and a finite rate."""
        reason = None
        if not (_finite(orientation_xyzw) and _finite(angular_velocity)):
            reason = "non_finite"
        elif abs(math.sqrt(sum(v * v for v in orientation_xyzw)) - 1.0) > UNIT_QUATERNION_TOLERANCE:
            reason = "not_unit_quaternion"
        return self._count("imu", reason)

    def finite(self, kind: str, arrays: Sequence[Any]) -> bool:
        """Only the values of a ``kind`` message whose names and lengths are known good (a payload
        shaped like an accepted one, mujoco_bridge.cdr_reader): all finite."""
        finite = all(_finite(a.tolist() if isinstance(a, np.ndarray) else a) for a in arrays)  # no numpy scalars
        return self._count(kind, None if finite else "non_finite")

    @staticmethod
    def _named(names: Sequence[str], expected: tuple[str, ...], *arrays: Sequence[float]) -> str | None:
        if len(names) != len(expected) or tuple(names) != expected:
            if len(names) != len(expected):
                return "wrong_count"
            return "wrong_names"  # a foreign order would swap joints: refused, not reordered
        if any(len(a) != len(expected) for a in arrays):
            return "length_mismatch"
        if not all(_finite(a) for a in arrays):
            return "non_finite"
        return None

    def _count(self, kind: str, reason: str | None) -> bool:
        if reason is None:
            return True
        self.rejected[f"{kind}_{reason}"] += 1
        return False

    @property
    def rejected_total(self) -> int:
        return sum(self.rejected.values())

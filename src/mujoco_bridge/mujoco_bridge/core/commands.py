"""Validation of joint effort commands before they reach the simulation.

A command that fails is dropped whole (never half-applied) and its reason
counted, so a misbehaving controller shows up on /diagnostics instead of
moving the robot in some surprising way.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray


class CommandValidator:
    """Maps joint-named efforts onto the simulation's joint order."""

    def __init__(self, joint_names: Sequence[str]) -> None:
        self.joint_names = tuple(joint_names)
        self._index = {n: i for i, n in enumerate(self.joint_names)}
        self._out = np.zeros(len(self.joint_names))
        self.rejected: Counter[str] = Counter()

    def validate(self, names: Sequence[str], efforts: Sequence[float]) -> NDArray[np.float64] | None:
        """Efforts in joint order, or None (and a counted reason) if malformed.

        Every joint must be named exactly once: a controller that forgets a
        joint would otherwise leave it limp without anyone noticing.
        """
        reason = self._check(names, efforts)
        if reason is not None:
            self.rejected[reason] += 1
            return None
        out = self._out
        for name, effort in zip(names, efforts, strict=True):
            out[self._index[name]] = effort
        return out.copy()

    def validate_ordered(self, efforts: Sequence[float] | NDArray[np.float64]) -> NDArray[np.float64] | None:
        """Efforts already in joint order, every joint once (a payload shaped like an accepted
        command, mujoco_bridge.cdr_reader): a copy, or None (counted) unless all are finite."""
        values = efforts.tolist() if isinstance(efforts, np.ndarray) else list(efforts)
        if not all(math.isfinite(e) for e in values):
            self.rejected["non_finite_effort"] += 1
            return None
        return np.array(values, dtype=np.float64)

    def _check(self, names: Sequence[str], efforts: Sequence[float]) -> str | None:
        if len(names) != len(efforts):
            return "length_mismatch"
        if len(names) != len(self.joint_names):
            return "wrong_joint_count"
        if any(n not in self._index for n in names):
            return "unknown_joint"
        if len(set(names)) != len(names):
            return "duplicate_joint"
        if not all(math.isfinite(e) for e in efforts):
            return "non_finite_effort"
        return None

    @property
    def rejected_total(self) -> int:
        return sum(self.rejected.values())

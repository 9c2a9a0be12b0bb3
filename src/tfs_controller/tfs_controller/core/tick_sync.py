"""Gathers the sensor messages of one control tick, matched by stamp.

DDS gives no order across topics, so the controller acts only once the IMU,
joint and contact messages of the same stamp are all in hand.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any


class TickSync:
    def __init__(self, kinds: Sequence[str]) -> None:
        self.kinds = tuple(kinds)
        self._stamp = -1
        self._parts: dict[str, Any] = {}
        self.dropped_stale = 0

    def put(self, kind: str, stamp_ns: int, msg: Any) -> dict[str, Any] | None:
        """Add one message; return {kind: msg} when the tick ``stamp_ns`` is complete."""
        if stamp_ns < self._stamp:
            self.dropped_stale += 1
            return None
        if stamp_ns > self._stamp:
            self._stamp = stamp_ns
            self._parts = {}
        self._parts[kind] = msg
        if len(self._parts) == len(self.kinds):
            parts, self._parts = self._parts, {}
            return parts
        return None

    def reset(self) -> None:
        self._stamp = -1
        self._parts = {}

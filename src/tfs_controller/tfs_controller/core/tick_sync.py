"""Gathers the sensor messages of one control tick, matched by stamp.

DDS gives no order across topics, so the controller acts only once the IMU,
joint and contact messages of the same stamp are all in hand.

Stamps the bridge never sends are dropped and counted, not followed: one older
than the last complete tick (stale), or more than ``max_ahead_ns`` ahead of it
(a message from the future). Ticks in progress are kept side by side (up to
``max_pending``), so a stray message with some other stamp cannot discard the
real tick's parts, and following it could not stall a lockstep graph: the
real ticks would all be "stale" after it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

MAX_AHEAD_NS = 1_000_000_000  # a tick is 1 ms; the bridge never jumps a second (pause keeps the clock)
MAX_PENDING = 16


class TickSync:
    def __init__(self, kinds: Sequence[str], max_ahead_ns: int = MAX_AHEAD_NS, max_pending: int = MAX_PENDING) -> None:
        self.kinds = tuple(kinds)
        self.max_ahead_ns = max_ahead_ns
        self.max_pending = max_pending
        self._done = -1  # stamp of the last complete tick
        self._pending: dict[int, dict[str, Any]] = {}
        self.dropped_stale = 0
        self.dropped_future = 0
        self.dropped_incomplete = 0  # ticks in progress given up (overtaken by a newer one, or too many)

    def put(self, kind: str, stamp_ns: int, msg: Any) -> dict[str, Any] | None:
        """Add one message; return {kind: msg} when the tick ``stamp_ns`` is complete."""
        if stamp_ns < self._done:
            self.dropped_stale += 1
            return None
        if self._done >= 0 and stamp_ns - self._done > self.max_ahead_ns:
            self.dropped_future += 1
            return None
        parts = self._pending.setdefault(stamp_ns, {})
        parts[kind] = msg  # a re-sent tick (same stamp) answers again
        if len(parts) == len(self.kinds):
            del self._pending[stamp_ns]
            self._done = stamp_ns
            older = [s for s in self._pending if s < stamp_ns]
            for s in older:
                del self._pending[s]
            self.dropped_incomplete += len(older)
            return parts
        if len(self._pending) > self.max_pending:
            del self._pending[max(self._pending)]  # the farthest ahead: the least likely to be real
            self.dropped_incomplete += 1
        return None

    def reset(self) -> None:
        self._done = -1
        self._pending = {}

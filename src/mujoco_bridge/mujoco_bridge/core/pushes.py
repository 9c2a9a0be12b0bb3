"""Scripted pushes on the trunk: a schedule of (start, end, force) windows."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from mujoco_bridge.core.errors import ConfigError

# The thesis pushes with tens of newtons (5.1.3); MuJoCo stays stable under 1e5 N on the trunk
# for seconds but reports NaN accelerations from 1e6 N on (probed). A push beyond 10 kN is a typo
# or a malformed /push message, not an experiment.
MAX_PUSH_FORCE_N = 10_000.0


@dataclass(frozen=True)
class Push:
    """A horizontal force on the trunk CoM, held constant over [start_s, end_s)."""

    start_s: float
    end_s: float
    force_n: float

    def __post_init__(self) -> None:
        values = (self.start_s, self.end_s, self.force_n)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"push values must be finite, got {values}")
        if self.start_s < 0.0 or self.end_s <= self.start_s:
            raise ValueError(f"push needs 0 <= start < end, got start {self.start_s} s, end {self.end_s} s")
        if abs(self.force_n) > MAX_PUSH_FORCE_N:
            raise ValueError(f"push force must satisfy |force| <= {MAX_PUSH_FORCE_N:g} N, got {self.force_n} N")

    def active(self, t_s: float) -> bool:
        return self.start_s <= t_s < self.end_s


def parse_push(text: str, source: str = "--push") -> Push:
    """``"T0:T1:FX"`` (seconds, seconds, newtons) -> Push; ConfigError on bad input."""
    parts = text.split(":")
    if len(parts) != 3:
        raise ConfigError(source, text, "expected START_S:END_S:FORCE_N, e.g. 2.0:5.0:20")
    try:
        start, end, force = (float(p) for p in parts)
        return Push(start, end, force)
    except ValueError as err:
        raise ConfigError(source, text, str(err)) from None


class PushSchedule:
    """Pushes known in advance plus pushes injected while running.

    Overlapping windows add up, as two people pushing at once would.
    """

    def __init__(self, pushes: Iterable[Push] = ()) -> None:
        self._pushes: list[Push] = list(pushes)

    def add(self, push: Push) -> None:
        self._pushes.append(push)

    @property
    def pushes(self) -> tuple[Push, ...]:
        return tuple(self._pushes)

    def force_at(self, t_s: float) -> float:
        return sum(p.force_n for p in self._pushes if p.active(t_s))

    def __bool__(self) -> bool:
        """Any push at all (none: the simulation need not ask every physics step)."""
        return bool(self._pushes)

"""Which leg is the stance leg, from the foot contact switches (debounced).

A leg becomes the stance leg at its touch-down: the swing foot must first be
seen airborne (every switch open) for ``airborne_ticks`` ticks, then touch
(any switch closed) for ``touch_ticks`` ticks, and at least ``min_swing_s``
must have passed since the last switch. The airborne requirement matters:
right after the other foot lands, the new swing foot is still on the ground
(double support), and its closed switches are no touch-down. ``min_swing_s``
rejects a scuff just after lift-off. A caller may also refuse a toe-only
contact (``toe_only_ok=False``, e.g. early and mid swing): on rising ground the
swing toe stubs the slope long before the foot is under the body, and taking
that stub for a touch-down hands the stance to a foot far behind its landing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from mujoco_bridge.core.robot import CONTACT_POINTS, FEET

LEFT, RIGHT = 0, 1  # same codes as tfs_pattern_gen.core.tfs
# Contact switch indices of each foot in CONTACT_POINTS order.
FOOT_SWITCHES: tuple[tuple[int, ...], tuple[int, ...]] = tuple(  # type: ignore[assignment]
    tuple(i for i, p in enumerate(CONTACT_POINTS) if p.startswith(f + "_")) for f in FEET
)
HEEL_SWITCHES: tuple[tuple[int, ...], tuple[int, ...]] = tuple(  # type: ignore[assignment]
    tuple(i for i, p in enumerate(CONTACT_POINTS) if p.startswith(f + "_heel")) for f in FEET
)


@dataclass(frozen=True)
class SupportConfig:
    touch_ticks: int = 3  # closed this many ticks in a row = touch-down (3 ms at 1 kHz)
    airborne_ticks: int = 10  # open this many ticks in a row before a touch-down counts
    min_swing_s: float = 0.15  # no touch-down sooner than this after the last switch


class SupportTracker:
    """Debounced stance-leg state machine; ``update`` returns True on a touch-down."""

    def __init__(self, stance: int = RIGHT, config: SupportConfig | None = None) -> None:
        self.config = config or SupportConfig()
        self.stance = stance
        self._closed_run = 0
        self._open_run = 0
        self._airborne_seen = False
        self._since_switch_s = 0.0
        self.touchdowns = 0

    @property
    def swing(self) -> int:
        return 1 - self.stance

    def reset(self, stance: int) -> None:
        self.__init__(stance, self.config)  # type: ignore[misc]

    def update(self, switches: ArrayLike, dt: float, toe_only_ok: bool = True) -> bool:
        """Feed one tick of the 8 contact switches (CONTACT_POINTS order, truthy = closed).

        ``toe_only_ok`` False: a swing-foot contact on the toe switches alone is no touch-down
        (it neither counts toward ``touch_ticks`` nor ends the airborne run).
        """
        s = np.asarray(switches, dtype=float).tolist()  # plain floats: 8 of them, every tick
        self._since_switch_s += dt
        swing = 1 - self.stance
        touching = False
        for i in FOOT_SWITCHES[swing]:  # any(...), without a generator every tick
            if s[i] > 0.5:
                touching = True
                break
        if touching and not toe_only_ok:
            touching = False
            for i in HEEL_SWITCHES[swing]:
                if s[i] > 0.5:
                    touching = True
                    break
        if touching:
            self._closed_run += 1
            self._open_run = 0
        else:
            self._open_run += 1
            self._closed_run = 0
            if self._open_run >= self.config.airborne_ticks:
                self._airborne_seen = True
        if (
            self._airborne_seen
            and self._closed_run >= self.config.touch_ticks
            and self._since_switch_s >= self.config.min_swing_s
        ):
            self.stance = self.swing
            self._closed_run = self._open_run = 0
            self._airborne_seen = False
            self._since_switch_s = 0.0
            self.touchdowns += 1
            return True
        return False

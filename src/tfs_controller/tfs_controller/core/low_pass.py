"""A first-order low-pass filter, one sample a control tick.

The push-force observer's estimate jumps at touch-downs, so every reader that thresholds it (the
push posture, the push stiffness reflex, the held-omega search) smooths it first with this.
"""

from __future__ import annotations


class LowPass:
    """``value`` follows the input with time constant ``time_constant_s`` (0: no smoothing)."""

    def __init__(self, time_constant_s: float) -> None:
        self.time_constant_s = time_constant_s
        self.value = 0.0

    def update(self, x: float, dt_s: float) -> float:
        """One sample ``dt_s`` after the last; the filtered value."""
        a = 1.0 if self.time_constant_s <= 0.0 else min(dt_s / self.time_constant_s, 1.0)
        self.value += a * (x - self.value)
        return self.value

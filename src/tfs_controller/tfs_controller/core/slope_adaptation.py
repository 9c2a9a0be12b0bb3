"""Leg pattern adjustment for slopes (thesis 5.3): sensed slope (eq 5.18) and c_h, c_k regressions.

- Eq 5.18: ``alpha = atan((z_II - z_I) / (x_II - x_I))`` with the actual ankle
  positions at touch-down (II: the foot that just landed, I: the other one),
  here from sensed joint angles and the IMU pitch only (both ankles relative
  to the hip, world frame).
- Eqs 5.16-5.17: cubic regressions ``c = a3 alpha^3 + a2 alpha^2 + a1 alpha + a0``
  (alpha in degrees) fitted for this robot over [3, 15] and [-15, -3] degrees
  (the thesis: 2-15, from its optimiser) to the (c_h, c_k) that ``tfs sweep
  slope`` chose per slope by walking episodes over a (c_h, c_k) grid
  (tfs_controller.posture_search; config/slope_regression.yaml, with the
  command that made it), not by the GA on the planned motion: the planned
  optimum for +10 deg does not walk (README "Where we depart from the
  thesis"). Gentler than ``FLAT_BAND_DEG``: the basic (flat) pattern's c_h,
  c_k; steeper than the fitted range: clamped to its end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from tfs_controller.core.step_length import LegGeometry, ankle_from_hip

CONFIG = Path(__file__).resolve().parent.parent / "config" / "slope_regression.yaml"
FLAT_BAND_DEG = 2.0  # |alpha| below this: the flat pattern (the thesis's ranges start at 2 degrees)


def sensed_slope(hip_i: float, knee_i: float, hip_ii: float, knee_ii: float, pitch: float,
                 geo: LegGeometry) -> float:
    """Eq 5.18 (rad, positive uphill): leg II just landed (front), leg I the other one."""
    xi, zi = ankle_from_hip(hip_i, knee_i, geo, pitch)
    xii, zii = ankle_from_hip(hip_ii, knee_ii, geo, pitch)
    dx = float(xii - xi)
    if abs(dx) < 1e-3:
        return 0.0
    return math.atan(float(zii - zi) / dx)


def fit_cubic(slopes_deg: list[float], values: list[float]) -> tuple[list[float], float]:
    """Least-squares cubic (coefficients a3..a0) and its residual norm, as eqs 5.16-5.17."""
    x, y = np.asarray(slopes_deg, float), np.asarray(values, float)
    deg = min(3, x.size - 1)
    coef = np.polyfit(x, y, deg)
    coef = np.concatenate([np.zeros(3 - deg), coef])
    return [float(c) for c in coef], float(np.linalg.norm(np.polyval(coef, x) - y))


@dataclass(frozen=True)
class SlopeRange:
    """One regression range (up or down): cubic coefficients a3..a0 for c_h and c_k."""

    low_deg: float
    high_deg: float
    c_h: tuple[float, ...]
    c_k: tuple[float, ...]

    def contains(self, alpha_deg: float) -> bool:
        return self.low_deg - 1e-9 <= alpha_deg <= self.high_deg + 1e-9

    def evaluate(self, alpha_deg: float) -> tuple[float, float]:
        """(c_h, c_k) at a slope; c_k not below 0 (a cubic between samples at 0 can dip below the
        straight knee, which the knee's stop and /tfs_pattern_gen's c_k range both refuse)."""
        a = min(max(alpha_deg, self.low_deg), self.high_deg)
        return float(np.polyval(self.c_h, a)), max(float(np.polyval(self.c_k, a)), 0.0)


@dataclass(frozen=True)
class SlopeModel:
    """c_h, c_k against the sensed slope, for one basic pattern."""

    pattern: str
    up: SlopeRange | None
    down: SlopeRange | None

    def offsets(self, alpha_rad: float) -> tuple[float, float] | None:
        """(c_h, c_k) for a slope, or None: keep the basic pattern's (|alpha| < 2 degrees)."""
        a = math.degrees(alpha_rad)
        if abs(a) < FLAT_BAND_DEG:
            return None
        rng = self.up if a > 0 else self.down
        return None if rng is None else rng.evaluate(a)


def _range(data: Any) -> SlopeRange | None:
    if not data:
        return None
    lo, hi = (float(v) for v in data["range_deg"])
    return SlopeRange(lo, hi, tuple(float(v) for v in data["c_h"]), tuple(float(v) for v in data["c_k"]))


def load_slope_model(path: Path | None = None, pattern: str = "x_sym") -> SlopeModel | None:
    """The regressions for ``pattern`` from config/slope_regression.yaml (None: not fitted)."""
    path = path or CONFIG
    if not path.is_file():
        return None
    doc = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    entry = (doc.get("patterns") or {}).get(pattern)
    if not entry:
        return None
    return SlopeModel(pattern, _range(entry.get("up")), _range(entry.get("down")))

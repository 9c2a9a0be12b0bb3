"""Terrain specs: flat, one slope, or a piecewise-linear slope profile.

``flat``, ``slope:DEG`` (a plane through the origin) or
``profile:DEG@X,DEG@X,...`` (slope DEG from X metres on, X increasing, the
first segment extending back to -inf). Height is continuous, piecewise
linear, 0 at x = 0. Slopes are radians, positive = uphill going +x.
"""

from __future__ import annotations

import bisect
import itertools
import math
import re
from dataclasses import dataclass, field

from mujoco_bridge.core.errors import ConfigError

SOURCE = "--terrain"
MAX_SLOPE_DEG = 45.0  # steeper than this no walking pattern in the thesis comes near
# The ground is built from MJCF boxes written with 9 significant digits (core.mjcf): breakpoints
# beyond a kilometre or closer than a millimetre would come out as zero-length boxes (MuJoCo
# refuses the model) or in the wrong place; no walk in the thesis comes near either.
MAX_PROFILE_X_M = 1000.0
MIN_SEGMENT_M = 0.001


@dataclass(frozen=True)
class Terrain:
    """Ground profile: ``breakpoints`` are ``(start_x_m, slope_rad)``, start_x increasing.

    The first segment also covers everything before its start_x.
    """

    spec: str
    breakpoints: tuple[tuple[float, float], ...]
    # Derived in __post_init__: segment starts, their heights relative to the first,
    # and the height at x = 0 (subtracted so that h(0) = 0).
    _xs: tuple[float, ...] = field(init=False, repr=False, compare=False)
    _rel: tuple[float, ...] = field(init=False, repr=False, compare=False)
    _h0: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.breakpoints:
            raise ValueError("Terrain needs at least one breakpoint")
        xs = [x for x, _ in self.breakpoints]
        if any(b <= a for a, b in itertools.pairwise(xs)):
            raise ValueError("Terrain breakpoints must have increasing x")
        rel = [0.0]
        for (x0, s0), (x1, _) in itertools.pairwise(self.breakpoints):
            rel.append(rel[-1] + math.tan(s0) * (x1 - x0))
        object.__setattr__(self, "_xs", tuple(xs))
        object.__setattr__(self, "_rel", tuple(rel))
        object.__setattr__(self, "_h0", self._raw_height(0.0))

    @property
    def name(self) -> str:
        """Filesystem-safe short name: ``flat``, ``slope10``, ``slope-10``, ``profile``."""
        kind = self.spec.partition(":")[0]
        if kind == "slope":
            return f"slope{math.degrees(self.breakpoints[0][1]):g}".replace(".", "p")
        return re.sub(r"[^A-Za-z0-9_-]", "_", kind) or "terrain"

    def _segment(self, x: float) -> int:
        # Right-continuous: a breakpoint belongs to the segment that starts there.
        return max(bisect.bisect_right(self._xs, x) - 1, 0)

    def _raw_height(self, x: float) -> float:
        i = self._segment(x)
        x0, slope = self.breakpoints[i]
        return self._rel[i] + math.tan(slope) * (x - x0)

    def height_at(self, x: float) -> float:
        """Ground height (m) at horizontal position x."""
        return self._raw_height(x) - self._h0

    def slope_at(self, x: float) -> float:
        """Ground slope (rad) at x; at a breakpoint, the slope of the segment starting there."""
        return self.breakpoints[self._segment(x)][1]

    def vertices(self) -> tuple[tuple[float, float], ...]:
        """(x, height) at every segment start: the corners of the profile."""
        return tuple((x, self.height_at(x)) for x in self._xs)


def _degrees(text: str, where: str) -> float:
    try:
        deg = float(text)
    except ValueError:
        raise ConfigError(SOURCE, where, f"not a number: {text!r}") from None
    if not math.isfinite(deg) or abs(deg) >= MAX_SLOPE_DEG:
        raise ConfigError(SOURCE, where, f"slope must satisfy |deg| < {MAX_SLOPE_DEG:g}, got {text}")
    return math.radians(deg)


def parse_terrain(spec: str) -> Terrain:
    """Parse ``flat``, ``slope:DEG`` or ``profile:DEG@X,...``; raise ConfigError("--terrain", ...)."""
    text = spec.strip() if isinstance(spec, str) else ""
    kind, sep, arg = text.partition(":")
    if text == "flat":
        return Terrain(spec=text, breakpoints=((0.0, 0.0),))
    if kind == "slope" and sep:
        return Terrain(spec=text, breakpoints=((0.0, _degrees(arg, "slope")),))
    if kind == "profile" and sep:
        points: list[tuple[float, float]] = []
        for i, item in enumerate(arg.split(",")):
            where = f"profile[{i}]"
            deg_text, at, x_text = item.partition("@")
            if not at:
                raise ConfigError(SOURCE, where, f"expected DEG@X, got {item!r}")
            slope = _degrees(deg_text, f"{where}.deg")
            try:
                x = float(x_text)
            except ValueError:
                raise ConfigError(SOURCE, f"{where}.x", f"not a number: {x_text!r}") from None
            if not math.isfinite(x):
                raise ConfigError(SOURCE, f"{where}.x", f"must be finite, got {x_text}")
            if abs(x) > MAX_PROFILE_X_M:
                raise ConfigError(SOURCE, f"{where}.x", f"must satisfy |X| <= {MAX_PROFILE_X_M:g} m, got {x_text}")
            if points and x <= points[-1][0]:
                raise ConfigError(SOURCE, f"{where}.x", f"X must increase, got {x:g} after {points[-1][0]:g}")
            if points and x - points[-1][0] < MIN_SEGMENT_M:
                raise ConfigError(SOURCE, f"{where}.x", f"segments must be at least {MIN_SEGMENT_M:g} m long, "
                                  f"got {x - points[-1][0]:g} m after X = {points[-1][0]:g}")
            points.append((x, slope))
        return Terrain(spec=text, breakpoints=tuple(points))
    raise ConfigError(SOURCE, "spec", f"expected flat, slope:DEG or profile:DEG@X,..., got {spec!r}")

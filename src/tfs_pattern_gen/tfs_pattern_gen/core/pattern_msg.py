"""A TFS pattern as a flat array: what /tfs_pattern carries (std_msgs/Float64MultiArray).

The pattern generator publishes parameters, not samples: the controller plays
the pattern itself with the same TfsClock, one hop per change instead of one
per tick, and a graph run follows exactly the reference an in-process run does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tfs_pattern_gen.core.tfs import N_GENES, TfsPattern
from tfs_pattern_gen.pattern_gen_params import ONLINE_PARAMS, SLOPE_PARAM

# The ranges /tfs_pattern_gen holds its parameters to (it never publishes others): a
# header outside them did not come from it.
_RANGES = {s.name: s for s in (*ONLINE_PARAMS, SLOPE_PARAM)}

LAYOUT_LABEL = "tfs_pattern_v1"
HEADER_FIELDS: tuple[str, ...] = (
    "omega_h_rad_s", "R_I", "R_II", "c_h_rad", "c_k_rad", "design_omega_h_rad_s", "slope_rad",
)
FIELDS: tuple[str, ...] = (*HEADER_FIELDS, *(f"x{i}" for i in range(N_GENES)))


def pattern_to_array(pattern: TfsPattern, slope_rad: float = 0.0) -> list[float]:
    x = pattern.chromosome
    c_h = float(x[15]) if pattern.c_h is None else pattern.c_h
    c_k = float(x[16]) if pattern.c_k is None else pattern.c_k
    head = [pattern.omega_h_rad_s, pattern.R_I, pattern.R_II, c_h, c_k,
            float(pattern.design_omega_h_rad_s or pattern.omega_h_rad_s), slope_rad]
    return [float(v) for v in head] + [float(v) for v in x]


def pattern_from_array(data: Sequence[float]) -> tuple[TfsPattern, float]:
    """(pattern, slope_rad); ValueError on a malformed array."""
    if len(data) != len(FIELDS):
        raise ValueError(f"a {LAYOUT_LABEL} array has {len(FIELDS)} values, got {len(data)}")
    if not all(math.isfinite(v) for v in data):
        raise ValueError("pattern values must be finite")
    omega, r1, r2, c_h, c_k, design, slope = data[: len(HEADER_FIELDS)]
    for name, value in zip(HEADER_FIELDS, data, strict=False):
        spec = _RANGES.get(name)
        reason = None if spec is None else spec.check(float(value))
        if reason is not None:
            raise ValueError(reason)
    if not design > 0.0:
        raise ValueError(f"design_omega_h_rad_s must be > 0, got {design}")
    x = np.asarray(data[len(HEADER_FIELDS):], dtype=float)
    return TfsPattern(x, omega, r1, r2, c_h, c_k, design_omega_h_rad_s=design), float(slope)

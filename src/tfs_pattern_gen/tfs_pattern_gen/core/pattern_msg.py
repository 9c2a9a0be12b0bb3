"""A TFS pattern as a flat array: what /tfs_pattern carries (std_msgs/Float64MultiArray).

The pattern generator publishes parameters, not samples: the controller plays
the pattern itself with the same TfsClock, one hop per change instead of one
per tick, and a graph run follows exactly the reference an in-process run does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tfs_pattern_gen.core.frontal import N_FRONTAL_GENES, DampingPattern, FrontalPattern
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
# A 3D pattern appends its hip-roll reference (core.frontal.FrontalPattern): D1..D5, eq 6.8's R
# and c, then eq 6.11's (c1, R1, c2) behind a flag (1: the two-half form), then strategy 2's
# damping reference (eqs 7.1-7.3: R_y m, phi m/s, k_d N m s/m, and beyond the thesis eq 7.3's
# spring k_p N m/m, 0 as printed) behind a flag (1: damping).
LAYOUT_LABEL_3D = "tfs_pattern_3d_v3"
FRONTAL_FIELDS: tuple[str, ...] = (*(f"D{i + 1}" for i in range(N_FRONTAL_GENES)), "frontal_r", "frontal_c_rad",
                                   "two_half", "c1_rad", "R1", "c2_rad",
                                   "damping", "r_y_m", "phi_m_s", "k_d_nm_s_m", "k_p_nm_m")
FIELDS_3D: tuple[str, ...] = (*FIELDS, *FRONTAL_FIELDS)


def pattern_to_array(pattern: TfsPattern, slope_rad: float = 0.0,
                     frontal: FrontalPattern | None = None) -> list[float]:
    """The /tfs_pattern array: FIELDS, and FRONTAL_FIELDS after them for a 3D pattern."""
    x = pattern.chromosome
    c_h = float(x[15]) if pattern.c_h is None else pattern.c_h
    c_k = float(x[16]) if pattern.c_k is None else pattern.c_k
    head = [pattern.omega_h_rad_s, pattern.R_I, pattern.R_II, c_h, c_k,
            float(pattern.design_omega_h_rad_s or pattern.omega_h_rad_s), slope_rad]
    out = [float(v) for v in head] + [float(v) for v in x]
    if frontal is not None:
        d = [*frontal.d[:N_FRONTAL_GENES], *([0.0] * (N_FRONTAL_GENES - len(frontal.d)))]
        halves = frontal.halves or (0.0, 0.0, 0.0)
        out += [*map(float, d), frontal.r, frontal.c, 1.0 if frontal.halves else 0.0, *map(float, halves)]
        dp = frontal.damping
        out += [0.0] * 5 if dp is None else [1.0, dp.r_y_m, dp.phi_m_s, dp.k_d_nm_s_m, dp.k_p_nm_m]
    return out


def frontal_from_array(data: Sequence[float]) -> FrontalPattern | None:
    """The frontal part of a /tfs_pattern array (None: a planar pattern); ValueError when malformed."""
    if len(data) == len(FIELDS):
        return None
    if len(data) != len(FIELDS_3D):
        raise ValueError(f"a {LAYOUT_LABEL} array has {len(FIELDS)} values, a {LAYOUT_LABEL_3D} one "
                         f"{len(FIELDS_3D)}; got {len(data)}")
    f = [float(v) for v in data[len(FIELDS):]]
    if not all(math.isfinite(v) for v in f):
        raise ValueError("frontal pattern values must be finite")
    d, (r, c, flag, c1, r1, c2, damped, r_y, phi, k_d, k_p) = tuple(f[:N_FRONTAL_GENES]), f[N_FRONTAL_GENES:]
    if flag not in (0.0, 1.0):
        raise ValueError(f"two_half must be 0 or 1, got {flag}")
    if damped not in (0.0, 1.0):
        raise ValueError(f"damping must be 0 or 1, got {damped}")
    damping = DampingPattern(r_y, phi, k_d, k_p) if damped else None  # ValueError beyond its bounds
    return FrontalPattern(d, r, c, (c1, r1, c2) if flag else None, damping)


def pattern_from_array(data: Sequence[float]) -> tuple[TfsPattern, float]:
    """(pattern, slope_rad) of a planar or 3D array (its sagittal part); ValueError on a malformed array."""
    if len(data) not in (len(FIELDS), len(FIELDS_3D)):
        raise ValueError(f"a {LAYOUT_LABEL} array has {len(FIELDS)} values (3D: {len(FIELDS_3D)}), "
                         f"got {len(data)}")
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
    x = np.asarray(data[len(HEADER_FIELDS):len(FIELDS)], dtype=float)
    return TfsPattern(x, omega, r1, r2, c_h, c_k, design_omega_h_rad_s=design), float(slope)

"""Step-length adjustment (thesis 5.2): planned step kinematics, phase-shift function, method-2 table.

Frames and times. The planned step is read in the right-stance half of the
cycle: the right foot touches down at ``t2``, is the stance leg (I) until the
left foot (II) lands at ``t5 = t2 + Ts``. The thesis times a step from its
``t0`` (the hips crossing, the start of the h+/h- humps), so ``t0`` and the
landing estimate ``t_hat`` of the look-up table are *step times* in
``[0, Ts)``: cycle time minus ``Ts`` over ``[Ts, T)``; the nominal landing is
at ``t_hat = t2`` (x_sym: 0.44 s, as the last column of table 5.5).

Scales. A leg's angle is ``c + R * hump`` (tfs_pattern_gen.core.tfs), so
``R_I`` / ``R_II`` scale the humps and not the offsets c_h / c_k; eqs 5.7-5.8
write ``R * theta``, which is the same when c_h = c_k = 0.

Equations:
- 5.7  ``S(t) = x_II - x_I`` (swing ankle ahead of the stance ankle),
- 5.8  ``H(t) = l1 cos(h) + l2 cos(h + k)`` (ankle below the hip),
- 5.9-5.12  at landing ``S = S0`` and ``H_II = H_I`` (plus ``S0 tan(slope)``
  on a slope: the front ankle is that much higher),
- 5.13-5.15 for each candidate ``t_hat`` solve the horizontal equation for
  ``R_II'(1k)`` and the vertical one for ``R_II'(2j)``; select the pair with
  the least ``|R_II'(2j) - R_II'(1k)|`` (section 5.2.2), rejecting any
  ``R_II'`` whose swing foot reaches the ground before ``t0 + t_hat``
  (premature landing).
- 5.6 stance phase ``P_t = theta_st + 0.5 (theta_h - theta_st)`` and the
  phase-shift function of 5.2.1 (``s_t = i / n * 0.5 T``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from tfs_pattern_gen.core.tfs import I_CH, I_CK, I_T2, RIGHT, TfsPattern

Array = NDArray[np.float64]
R_GRID = np.round(np.arange(0.30, 2.0001, 0.005), 4)  # R_II' candidates (pattern_gen range is 0.1-2.0)
SAMPLES = 400  # samples over the stance (Ts): 1.8 ms at x_sym
PHASE_PORTIONS = 100  # n of the phase-shift function
LANDING_TOL_M = 0.005  # a foot this close to the ground at the planned touch-down lands there


@dataclass(frozen=True)
class LegGeometry:
    """Thigh and shank lengths l1, l2 (m), from the robot file."""

    l1: float
    l2: float


def leg_angles(hip: Array | float, knee: Array | float, pitch: float = 0.0) -> tuple[Array, Array]:
    """World thigh angle and world stance-leg (hip-to-ankle) angle from joint angles and trunk pitch.

    Positive = the lower end behind the upper one (reading-notes section 1).
    """
    h = np.asarray(hip, float) + pitch
    return h, h + np.asarray(knee, float)


def ankle_from_hip(hip: Array | float, knee: Array | float, geo: LegGeometry,
                   pitch: float = 0.0) -> tuple[Array, Array]:
    """Ankle (x forward, z up) relative to the hip, world frame (eqs 5.7-5.8 per leg)."""
    h, hk = leg_angles(hip, knee, pitch)
    return -(geo.l1 * np.sin(h) + geo.l2 * np.sin(hk)), -(geo.l1 * np.cos(h) + geo.l2 * np.cos(hk))


def stance_phase_value(hip: Array | float, knee: Array | float, geo: LegGeometry, pitch: float = 0.0) -> Array:
    """Eq 5.6: ``P_t = theta_st + 0.5 (theta_h - theta_st)``.

    theta_h: the stance thigh's world angle; theta_st: the angle of the line
    from the stance ankle to the hip (fig. 5.3), both from the vertical.
    """
    x, z = ankle_from_hip(hip, knee, geo, pitch)
    theta_st = np.arctan2(-x, -z)  # hip-to-ankle line: positive when the ankle is behind the hip
    theta_h = np.asarray(hip, float) + pitch
    return theta_st + 0.5 * (theta_h - theta_st)


class StepKinematics:
    """The planned right-stance step of a pattern, split into offsets and unscaled humps.

    Arrays over ``u``, the time since the stance foot's touch-down, ``[0, Ts]``.
    """

    def __init__(self, pattern: TfsPattern, geo: LegGeometry, samples: int = SAMPLES) -> None:
        base = pattern.with_changes(R_I=1.0, R_II=1.0)
        x = base.effective_chromosome()
        self.geo = geo
        self.pattern = pattern
        self.ts = base.step_period_s
        self.t2 = float(x[I_T2])
        self.u = np.linspace(0.0, self.ts, samples + 1)
        q = base.at_time(self.t2 + self.u).q  # (6, N)
        self.c_h, self.c_k = float(x[I_CH]), float(x[I_CK])
        st, sw = 3 * RIGHT, 3 * (1 - RIGHT)
        self.hump = {  # (hip, knee) humps of the stance (I) and swing (II) legs
            "I": (q[st] - self.c_h, q[st + 1] - self.c_k),
            "II": (q[sw] - self.c_h, q[sw + 1] - self.c_k),
        }

    def step_time(self, u: Array | float) -> Array:
        """Thesis step time (since the hips' crossing t0 or t3) of a time since touch-down."""
        return np.mod(self.t2 + np.asarray(u, float), self.ts)

    def u_of_step_time(self, t: float) -> float:
        """Inverse of ``step_time`` over the stance: step time -> time since touch-down, in (0, Ts]."""
        u = float((t - self.t2) % self.ts)
        return self.ts if u < 1e-9 else u

    def angles(self, leg: str, r: Array | float) -> tuple[Array, Array]:
        """Hip, knee of leg "I" or "II" at scale(s) r: (..., N) with r shaped (..., 1)."""
        hh, kh = self.hump[leg]
        r = np.asarray(r, float)
        return self.c_h + r * hh, self.c_k + r * kh

    def ankle(self, leg: str, r: Array | float) -> tuple[Array, Array]:
        return ankle_from_hip(*self.angles(leg, r), self.geo)

    def step_length(self, r_i: float, r_ii: Array | float) -> Array:
        """Eq 5.7: S(u) = x_II - x_I."""
        return self.ankle("II", r_ii)[0] - self.ankle("I", r_i)[0]

    def landing_gap(self, r_i: float, r_ii: Array | float, slope_rad: float = 0.0) -> Array:
        """Swing ankle height above its landing height: ``H_I - H_II - S tan(slope)`` (eqs 5.8, 5.12)."""
        xi, zi = self.ankle("I", r_i)
        xii, zii = self.ankle("II", r_ii)
        return (zii - zi) - (xii - xi) * math.tan(slope_rad)

    def natural_landing(self, r_i: float, r_ii: float, slope_rad: float = 0.0,
                        after_u: float = 0.0) -> tuple[float, float] | None:
        """(u, S) of the first landing after ``after_u``: the gap crossing zero downward.

        No crossing but the foot within ``LANDING_TOL_M`` of the ground at Ts: it lands at
        Ts (the controller holds the planned touch-down posture until contact).
        """
        gap = self.landing_gap(r_i, r_ii, slope_rad)
        ok = self.u > after_u
        idx = np.flatnonzero(ok[1:] & (gap[:-1] > 0.0) & (gap[1:] <= 0.0)) + 1
        if idx.size == 0:
            if abs(gap[-1]) > LANDING_TOL_M:
                return None
            return float(self.u[-1]), float(self.step_length(r_i, r_ii)[-1])
        i = int(idx[0])
        f = gap[i - 1] / (gap[i - 1] - gap[i])
        u = float(self.u[i - 1] + f * (self.u[i] - self.u[i - 1]))
        s = self.step_length(r_i, r_ii)
        return u, float(s[i - 1] + f * (s[i] - s[i - 1]))

    def stance_phase_curve(self, r_i: float) -> Array:
        """Eq 5.6 along the planned stance (trunk upright) at stance scale ``r_i``."""
        return stance_phase_value(*self.angles("I", r_i), self.geo)


def _roots(values: Array, grid: Array) -> list[float]:
    """Linear-interpolated zeros of ``values`` sampled on ``grid`` (1-D)."""
    sgn = np.sign(values)
    idx = np.flatnonzero(sgn[:-1] * sgn[1:] <= 0)
    out = []
    for i in idx:
        a, b = values[i], values[i + 1]
        f = 0.0 if a == b else a / (a - b)
        out.append(float(grid[i] + f * (grid[i + 1] - grid[i])))
    return out


@dataclass(frozen=True)
class Method2Entry:
    """One look-up-table record (table 5.5): index (S0, R_I', t0) -> (R_II', t_hat)."""

    s0_m: float
    r_i: float
    t0_s: float  # step time of the update
    r_ii: float
    t_hat_s: float  # step time of the landing
    residual: float  # |R_II'(2j) - R_II'(1k)| of the selected pair


def solve_method2(kin: StepKinematics, s0_m: float, r_i: float, t0_s: float,
                  slope_rad: float = 0.0, r_grid: Array = R_GRID, dx_m: float = 0.0,
                  dz_m: float = 0.0, lag_s: float = 0.0) -> Method2Entry | None:
    """Eqs 5.13-5.15 and the selection rule of section 5.2.2 (None: no admissible solution).

    ``dx_m``, ``dz_m``: the stance ankle's measured position relative to the hip minus the
    planned one at ``t0`` (the posture sensed at X = 0), assumed to persist to the landing:
    the table is then solved for the robot's actual stance posture, not the planned one.
    ``lag_s``: the stance leg runs this much behind the pattern's clock (the swing leg follows
    the clock): the stance ankle at time u is the planned one at u - lag.
    """
    u0 = kin.u_of_step_time(t0_s)
    r = r_grid[:, None]
    xi, zi = kin.ankle("I", r_i)
    if lag_s:
        ul = np.clip(kin.u - lag_s, 0.0, kin.ts)
        xi, zi = np.interp(ul, kin.u, xi), np.interp(ul, kin.u, zi)
    xii, zii = kin.ankle("II", r)
    s = xii - xi - dx_m  # (M, N), eq 5.7
    gap = (zii - zi) - s * math.tan(slope_rad) - dz_m  # eq 5.12
    best: tuple[float, float, float] | None = None  # (residual, r_ii, u)
    for j in np.flatnonzero(kin.u > u0 + 1e-9):
        r1 = _roots(s[:, j] - s0_m, r_grid)  # horizontal constraint (5.11)
        r2 = _roots(gap[:, j], r_grid)  # vertical constraint (5.12)
        for a in r1:
            for b in r2:
                res = abs(b - a)
                if best is None or res < best[0]:
                    best = (res, 0.5 * (a + b), float(kin.u[j]))
    if best is None or best[0] > 0.05:
        return None
    res, r_ii, u_land = best
    # No premature landing: the swing foot stays above its landing height between t0 and t_hat.
    xii1, zii1 = kin.ankle("II", r_ii)
    g = (zii1 - zi) - (xii1 - xi - dx_m) * math.tan(slope_rad) - dz_m
    between = (kin.u > u0 + 1e-9) & (kin.u < u_land - 0.02 * kin.ts)
    if np.any(g[between] <= 0.0):
        return None
    return Method2Entry(s0_m, r_i, t0_s, round(r_ii, 4), round(float(kin.step_time(u_land)), 4), round(res, 4))


def equal_scale_for_step_length(kin: StepKinematics, s0_m: float, slope_rad: float = 0.0,
                                r_grid: Array = R_GRID) -> float | None:
    """Method 1 inverse: the R = R_I = R_II whose planned landing step length is S0."""
    lengths = []
    for r in r_grid:
        land = kin.natural_landing(float(r), float(r), slope_rad, after_u=0.3 * kin.ts)
        lengths.append(np.nan if land is None else land[1])
    v = np.asarray(lengths) - s0_m
    ok = np.isfinite(v)
    roots = _roots(v[ok], r_grid[ok])
    return min(roots, key=lambda x: abs(x - 1.0)) if roots else None


class Method2Table:
    """The look-up table of section 5.2.2, filled on demand and memoised on a (S0, R_I', t0) grid."""

    def __init__(self, kin: StepKinematics, slope_rad: float = 0.0, r_step: float = 0.01,
                 t_step_s: float = 0.01) -> None:
        self.kin = kin
        self.slope_rad = slope_rad
        self.r_step, self.t_step = r_step, t_step_s
        self._solve = lru_cache(maxsize=4096)(self._solve_uncached)

    def _solve_uncached(self, s0: float, r_i: float, t0: float, dx: float = 0.0,
                        dz: float = 0.0, lag: float = 0.0) -> Method2Entry | None:
        return solve_method2(self.kin, s0, r_i, t0, self.slope_rad, dx_m=dx, dz_m=dz, lag_s=lag)

    def lookup(self, s0_m: float, r_i: float, t0_s: float, dx_m: float = 0.0,
               dz_m: float = 0.0, lag_s: float = 0.0) -> Method2Entry | None:
        """The record nearest the index (R_I' to r_step, t0 to t_step, offsets to 1 mm, lag to 5 ms)."""
        key = (round(s0_m, 3), round(round(r_i / self.r_step) * self.r_step, 4),
               round(round(t0_s / self.t_step) * self.t_step, 4), round(dx_m, 3), round(dz_m, 3),
               round(round(lag_s / 0.005) * 0.005, 3))
        return self._solve(*key)

    def stance_lag(self, r_i: float, u_s: float, hip: float, knee: float, pitch: float = 0.0) -> float:
        """How far (s) the measured stance posture is behind the pattern's clock ``u_s``.

        The planned time whose stance ankle x (relative to the hip) matches the measured one:
        x runs monotonically backward over the stance.
        """
        xp, _ = self.kin.ankle("I", r_i)
        xm, _ = ankle_from_hip(hip, knee, self.kin.geo, pitch)
        order = np.argsort(-xp)  # xp decreases with u
        u_star = float(np.interp(-float(xm), -xp[order], self.kin.u[order]))
        return u_s - u_star

    def stance_offset(self, r_i: float, u_s: float, hip: float, knee: float,
                      pitch: float = 0.0) -> tuple[float, float]:
        """Measured minus planned stance ankle (relative to the hip) at ``u_s`` since touch-down."""
        xp, zp = self.kin.ankle("I", r_i)
        j = int(np.clip(np.searchsorted(self.kin.u, u_s), 0, self.kin.u.size - 1))
        xm, zm = ankle_from_hip(hip, knee, self.kin.geo, pitch)
        return float(xm - xp[j]), float(zm - zp[j])

    def rows(self, s0_m: float, r_values: list[float], t0_s: float) -> list[Method2Entry | None]:
        """Part of the table, as table 5.5 (one S0 and t0, several R_I')."""
        return [self.lookup(s0_m, r, t0_s) for r in r_values]


class PhaseShift:
    """Stance phase-shift function (section 5.2.1) for one pattern and stance scale.

    The stance (Ts = 0.5 T) is cut into n portions with P_i = P(i Ts / n) of the
    *new* pattern; a measured P_t between P_i and P_i+1 maps to
    ``s_t = i / n * 0.5 T``, the time since touch-down at which the new pattern's
    stance posture matches; below P_min 0, above P_max 0.5 T.
    """

    def __init__(self, kin: StepKinematics, r_i: float, n: int = PHASE_PORTIONS) -> None:
        idx = np.linspace(0, kin.u.size - 1, n + 1).round().astype(int)
        self.p = kin.stance_phase_curve(r_i)[idx]
        self.n = n
        self.half_period = kin.ts

    def __call__(self, p_t: float) -> float:
        p = self.p
        if p_t <= p.min():
            return 0.0
        if p_t >= p.max():
            return self.half_period
        i = int(np.flatnonzero((p[:-1] <= p_t) & (p[1:] > p_t))[0]) if np.any(
            (p[:-1] <= p_t) & (p[1:] > p_t)) else int(np.argmin(np.abs(p - p_t)))
        return i / self.n * self.half_period

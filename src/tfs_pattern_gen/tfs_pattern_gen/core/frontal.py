"""Frontal-plane (lateral) TFS references, thesis chapters 6-7.

Plain functions of time within one step (``t`` in ``[0, T]``, ``T`` the step
period), vectorised over numpy arrays.

Eq 6.10 sums every order ``i = 1 .. 2k + 1`` (an odd number of terms, the
printed upper limit), not odd orders only: ``sum_i D_i sin(i w t)``, with
``D`` given as ``[D_1, D_2, ..., D_n]``.

Eq 6.10 / 6.11, second half. As printed, the second piece is
``c2 + R2 sum D2i sin(i w2 (t - Tm))``, which starts at c2, yet the printed
continuity condition ``c1 + R1 sum D1i = c2 + R2 sum D2i`` (and the text: "to
ensure continuity at t = T/2", fig. 6.6) needs the second piece to start at
its peak and return to c2 at t = T. We therefore write the second piece
mirrored, ``c2 + R2 sum D2i sin(i w2 (T - t))``: it is c2 at T and
``c2 + R2 sum D2i sin(i pi / 2)`` at Tm. For the single-term eq 6.11 this is
exactly the printed condition; with higher orders ``sin(i pi / 2)`` is
1, 0, -1, 0, ... and the printed ``sum D_i`` is not the value at Tm, so
`continuity_gap_6_10` uses the value at Tm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray


def lateral_tfs_6_8(t: ArrayLike, d: ArrayLike, step_period_s: float, r: float = 1.0, c: float = 0.0) -> NDArray:
    """Hip roll reference ``R sum_i D_i sin(i w t) + c``, ``w = pi / T`` (eq 6.8)."""
    t = np.asarray(t, dtype=float)
    d = np.asarray(d, dtype=float)
    i = np.arange(1, d.size + 1)
    w = np.pi / step_period_s
    return r * (d * np.sin(np.multiply.outer(t, i * w))).sum(-1) + c


def _sines(coef: NDArray, arg: NDArray) -> NDArray:
    """sum_i coef_i sin(i arg), i = 1 .. n (eq 6.10: every order up to 2k + 1)."""
    orders = np.arange(1, coef.size + 1)
    return (coef * np.sin(np.multiply.outer(arg, orders))).sum(-1)


def lateral_tfs_6_10(
    t: ArrayLike,
    step_period_s: float,
    t_m: float,
    d1: ArrayLike,
    d2: ArrayLike,
    c1: float,
    r1: float,
    c2: float,
    r2: float,
) -> NDArray:
    """Two-piece lateral reference joined at ``Tm`` (eq 6.10; d1, d2 the amplitudes of orders 1 .. n).

    ``w1 = pi / (2 Tm)`` on ``[0, Tm]``, ``w2 = pi / (2 (T - Tm))`` on ``[Tm, T]``
    (second piece mirrored, see the module docstring).
    """
    t = np.asarray(t, dtype=float)
    d1 = np.atleast_1d(np.asarray(d1, dtype=float))
    d2 = np.atleast_1d(np.asarray(d2, dtype=float))
    w1 = np.pi / (2.0 * t_m)
    w2 = np.pi / (2.0 * (step_period_s - t_m))
    first = c1 + r1 * _sines(d1, w1 * t)
    second = c2 + r2 * _sines(d2, w2 * (step_period_s - t))
    return np.where(t <= t_m, first, second)


def continuity_gap_6_10(d1: ArrayLike, d2: ArrayLike, c1: float, r1: float, c2: float, r2: float) -> float:
    """Jump of eq 6.10 at Tm (0 when the continuity condition holds)."""
    d1 = np.atleast_1d(np.asarray(d1, dtype=float))
    d2 = np.atleast_1d(np.asarray(d2, dtype=float))
    half = np.array(np.pi / 2.0)
    return float(c2 + r2 * _sines(d2, half) - (c1 + r1 * _sines(d1, half)))


def lateral_tfs_6_11(
    t: ArrayLike, step_period_s: float, d1: float, c1: float, r1: float, c2: float, r2: float
) -> NDArray:
    """Fundamental-only lateral reference (eq 6.11): ``w1 = w2 = pi / T``, joined at T/2."""
    half = 0.5 * step_period_s
    return lateral_tfs_6_10(t, step_period_s, half, [d1], [d1], c1, r1, c2, r2)


def r1_for_continuity(d1: float, c1: float, c2: float, r2: float) -> float:
    """R1 from ``c1 + R1 D1 = c2 + R2 D1`` (eq 6.11), used when c1 is adjusted (sec. 6.3.1)."""
    if d1 == 0.0:
        raise ValueError("D1 must be non-zero")
    return (c2 + r2 * d1 - c1) / d1


N_FRONTAL_GENES = 5  # D1..D5 of eq 6.9

# Bounds of a damping pattern's fields (DampingPattern): beyond them a value is a typo, not a gait.
MAX_R_Y_M = 0.5
MAX_PHI_M_S = 1.0
MAX_K_D_NM_S_M = 1e4
MAX_K_P_NM_M = 1e5


@dataclass(frozen=True)
class DampingPattern:
    """The frontal reference of strategy 2 (thesis 7.1): the lateral velocity the stance ankle's
    damping torque drives the CoM to, ``y_dot_hat = R_y w cos(w t) + phi`` (eq 7.2, from eq 7.1's
    ``y_hat = R_y sin(w t) + phi t``), ``w`` the stride frequency (pi / step period), ``t`` the
    time since the step's touch-down; torque ``tau' = k_d (y_dot_hat - y_dot)`` (eq 7.3, k_p = 0).

    Units (the thesis gives none, and its R_y = 0.4 cannot be metres on HOAP-I; README, "Where we
    depart"): ``y`` is the whole-body CoM's lateral position in the stance leg's sense (positive
    toward the stance foot), in metres, so ``r_y_m`` is the planned lateral excursion over the
    step (m), ``phi_m_s`` a constant lateral velocity added to the whole step (m/s; positive:
    toward the stance foot), ``k_d_nm_s_m`` the ankle roll torque per m/s of velocity error.
    A balance learner changes ``phi`` once a step (``with_phi``).

    Beyond the thesis, ``k_p_nm_m`` (default 0: the thesis's eq 7.3 exactly) adds the spring eq 7.3
    sets to zero, ``tau' = k_p (y_hat - y) + k_d (y_dot_hat - y_dot)``, its ``y_hat`` eq 7.1 from
    the symmetric gait's touch-down position (``position_reference``): with k_p = 0 a sideways
    offset of the hips over the feet carries over from step to step (legs parallel, eq 6.6).
    """

    r_y_m: float
    phi_m_s: float = 0.0
    k_d_nm_s_m: float = 1.0
    k_p_nm_m: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.r_y_m) and 0.0 <= self.r_y_m <= MAX_R_Y_M):
            raise ValueError(f"damping R_y must be within [0, {MAX_R_Y_M}] m, got {self.r_y_m}")
        if not (math.isfinite(self.phi_m_s) and abs(self.phi_m_s) <= MAX_PHI_M_S):
            raise ValueError(f"damping phi must be within +-{MAX_PHI_M_S} m/s, got {self.phi_m_s}")
        if not (math.isfinite(self.k_d_nm_s_m) and 0.0 < self.k_d_nm_s_m <= MAX_K_D_NM_S_M):
            raise ValueError(f"damping k_d must be > 0 and at most {MAX_K_D_NM_S_M:g} N m s/m, got {self.k_d_nm_s_m}")
        if not (math.isfinite(self.k_p_nm_m) and 0.0 <= self.k_p_nm_m <= MAX_K_P_NM_M):
            raise ValueError(f"damping k_p must be within [0, {MAX_K_P_NM_M:g}] N m/m, got {self.k_p_nm_m}")

    def with_phi(self, phi_m_s: float) -> DampingPattern:
        """The same pattern with another phi (the balance learner's action, thesis 7.1)."""
        return replace(self, phi_m_s=float(phi_m_s))

    def position_at(self, t_s: float, omega_rad_s: float) -> float:
        """``y_hat = R_y sin(w t) + phi t`` (eq 7.1), m from the touch-down's position."""
        return self.r_y_m * math.sin(omega_rad_s * t_s) + self.phi_m_s * t_s

    def velocity_at(self, t_s: float, omega_rad_s: float) -> float:
        """``y_dot_hat = R_y w cos(w t) + phi`` (eq 7.2), m/s toward the stance foot."""
        return self.r_y_m * omega_rad_s * math.cos(omega_rad_s * t_s) + self.phi_m_s

    def position_reference(self, t_s: float, omega_rad_s: float, foot_spacing_m: float) -> float:
        """Eq 7.1's ``y_hat`` as a position from the stance ankle (m, stance sense), for ``k_p``:
        ``y_hat = y_0 + R_y sin(w t) + phi t`` with ``y_0 = -(s + phi T) / 2``, ``s`` the lateral
        distance of the two ankles (the legs parallel, eq 6.6: the hip spacing), ``T = pi / w``
        the step period. ``y_0`` is where the symmetric gait of this reference touches down: it
        ends the step at ``y_0 + phi T`` from the old ankle, which is ``-(s + y_0 + phi T) = y_0``
        from the new one (the other side, the sense reversed). So ``y_hat`` is the same at every
        touch-down, and a CoM offset from it (the hips leaning over the feet) is pushed back."""
        y_0 = -0.5 * (foot_spacing_m + self.phi_m_s * math.pi / omega_rad_s)
        return y_0 + self.position_at(t_s, omega_rad_s)

    def torque(self, y_dot_hat_m_s: float, y_dot_m_s: float, y_hat_m: float = 0.0, y_m: float = 0.0) -> float:
        """``tau' = k_p (y_hat - y) + k_d (y_dot_hat - y_dot)`` (eq 7.3; the thesis's k_p = 0 is
        the default; ``y_dot_hat`` from ``velocity_at``, ``y_hat`` from ``position_reference``):
        the torque on the stance leg about its ankle that pushes the CoM toward the stance foot
        (N m; the joint torque is its reaction)."""
        return self.k_p_nm_m * (y_hat_m - y_m) + self.k_d_nm_s_m * (y_dot_hat_m_s - y_dot_m_s)


@dataclass(frozen=True)
class FrontalPattern:
    """The hip-roll reference of one step, in the stance leg's sense (positive: the trunk over
    the stance foot), from the step's touch-down (t = 0) to the next (t = T, the step period).

    Eq 6.8 (``R sum D_i sin(i pi t / T) + c``) unless ``halves = (c1, R1, c2)`` is given: then
    eq 6.11 with D1, R2 from its continuity condition ``c1 + R1 D1 = c2 + R2 D1``.

    ``damping`` set: strategy 2 (thesis 7.1, ``DampingPattern``): the stance ankle roll is the
    damping force generator of eq 7.3 instead of eq 6.5's drive of the hip roll to this reference
    (the hip roll reference is then only recorded).
    """

    d: tuple[float, ...]
    r: float = 1.0
    c: float = 0.0
    halves: tuple[float, float, float] | None = None
    damping: DampingPattern | None = None

    def __post_init__(self) -> None:
        if not self.d or not all(math.isfinite(v) and abs(v) <= math.pi for v in self.d):
            raise ValueError(f"frontal D must be finite amplitudes within +-pi rad, got {list(self.d)}")
        if not (math.isfinite(self.r) and math.isfinite(self.c)):
            raise ValueError("frontal R and c must be finite")
        if self.halves is not None:
            if len(self.halves) != 3 or not all(math.isfinite(v) for v in self.halves):
                raise ValueError(f"frontal (c1, R1, c2) must be three finite numbers, got {self.halves}")
            if self.d[0] == 0.0:
                raise ValueError("eq 6.11 needs a non-zero D1")

    @property
    def r2(self) -> float:
        """R2 of eq 6.11 (continuity at T/2)."""
        if self.halves is None:
            raise ValueError("R2 exists only for the two-half form (c1, R1, c2)")
        c1, r1, c2 = self.halves
        return (c1 + r1 * self.d[0] - c2) / self.d[0]

    def with_halves(self, c1: float, r1: float, c2: float) -> FrontalPattern:
        return replace(self, halves=(float(c1), float(r1), float(c2)))

    def with_c1(self, c1: float) -> FrontalPattern:
        """Eq 6.11 with another c1, R1 from continuity, c2 and R2 kept (6.3.1, fig. 6.6: strategy 1's
        action moves the first half's offset only)."""
        if self.halves is None:
            raise ValueError("c1 exists only for eq 6.11's two-half form (c1, R1, c2)")
        c1_now, _, c2 = self.halves
        if c1 == c1_now:
            return self  # as written, not R1 recomputed (a graph and an in-process run alike)
        return self.with_halves(c1, r1_for_continuity(self.d[0], c1, c2, self.r2), c2)

    def with_damping(self, damping: DampingPattern | None) -> FrontalPattern:
        """The same reference with strategy 2's damping pattern (None: back to eq 6.5)."""
        return replace(self, damping=damping)

    def sample_at(self, t_s: float, step_period_s: float) -> tuple[float, float]:
        """``sample`` at one time, in plain floats (the controller's per-tick call)."""
        period = float(step_period_s)
        t = min(max(float(t_s), 0.0), period)
        w = math.pi / period
        if self.halves is None:
            q, qd = self.c, 0.0
            for i, d in enumerate(self.d, start=1):
                q += self.r * d * math.sin(i * w * t)
                qd += self.r * d * i * w * math.cos(i * w * t)
            return q, qd
        c1, r1, c2 = self.halves
        c, r = (c1, r1) if t <= 0.5 * period else (c2, self.r2)
        d1 = self.d[0]
        return c + r * d1 * math.sin(w * t), r * d1 * w * math.cos(w * t)

    def sample(self, t_s: ArrayLike, step_period_s: float) -> tuple[NDArray, NDArray]:
        """Reference and its rate at ``t_s`` seconds since the touch-down (clipped to [0, T])."""
        period = float(step_period_s)
        t = np.clip(np.asarray(t_s, dtype=float), 0.0, period)
        w = math.pi / period
        if self.halves is None:
            i = np.arange(1, len(self.d) + 1)
            d = np.asarray(self.d)
            arg = np.multiply.outer(t, i * w)
            q = self.r * (d * np.sin(arg)).sum(-1) + self.c  # eq 6.8
            qd = self.r * (d * i * w * np.cos(arg)).sum(-1)
            return q, qd
        c1, r1, c2 = self.halves
        d1, r2 = self.d[0], self.r2
        first = t <= 0.5 * period
        # eq 6.11; second half mirrored to meet c2 at T (module docstring).
        q = np.where(first, c1 + r1 * d1 * np.sin(w * t), c2 + r2 * d1 * np.sin(w * t))
        qd = np.where(first, r1 * d1 * w * np.cos(w * t), r2 * d1 * w * np.cos(w * t))
        return q, qd

"""Truncated Fourier Series (TFS) sagittal joint pattern, thesis eqs 3.5-3.11.

Timeline and signs follow reading-notes section 1. With ``Ts = pi / omega_h``
(step period) and ``T = 2 Ts`` (gait cycle): ``t0 = 0, t3 = Ts, t4 = t1 + Ts,
t5 = t2 + Ts, t6 = T``. Hip positive = thigh backward, knee positive = flexion.

The right leg is written in its cycle time ``tau = t mod T``; the left leg is
the right leg half a cycle later (``tau_left = (t + Ts) mod T``), which is
exactly what eqs 3.5-3.7 say (the left hip/knee are the right ones shifted by
``(t6 - t0) / 2``).

Scales R_I / R_II (thesis ch. 5.1-5.2). Eqs 3.10-3.11 have one R; chapter 5
splits it into R_I "scaling parameter of the stance leg" and R_II "of the
swing leg" (method 1 sets R_II = R_I). We read this as: a leg's hip and knee
TFS amplitudes are scaled by R_I while that leg is in support and by R_II
while it swings, its phase being given by the same timeline (right support
``[t2, t5)``). With R_I = R_II every trajectory is continuous; with
R_I != R_II the amplitude (not the offset c_h / c_k) jumps at the phase
switches, which is the thesis's instantaneous step-length change.

Ankles. The swing ankle keeps the sole parallel to the terrain. The notes
write ``a = -(h + k) + slope`` with ``slope`` the ground pitch in the joints'
sense; the robot's pitch is positive toe-down (mujoco_bridge.core.robot) while
``Terrain.slope_at`` is positive uphill, so in terrain terms
``a = -(h + k) - slope_rad`` (foot pitch h + k + a = -slope_rad). The stance
ankle is not planned (the controller applies a torque only); we output the
same flat-foot value for it, which is the planned-motion assumption (stance
foot flat) and what a position-tracking consumer would need.

Online changes (phase-continuous rule). A pattern is a function of the gait
phase ``phi = t / T`` in ``[0, 1)``: t1 and t2 are kept as fractions of Ts
(``t1 / Ts`` and ``t2 / Ts`` at the design frequency, reading-notes section 1),
so a change of omega_h rescales the whole timeline. A running pattern keeps
``phi`` as its state (`TfsClock`), advancing it by ``dt * omega_h / (2 pi)``
with the omega_h in force; changing omega_h, R_I, R_II, c_h or c_k between two
steps changes neither phi nor the phase windows (support leg, knee lock), so
the gait phase is continuous. Positions follow the new parameters at once:
omega_h changes alone leave positions continuous (same phi -> same angles);
R and c changes make the jump the thesis applies (ch. 5.1-5.3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mujoco_bridge.core.robot import JOINT_NAMES as JOINT_NAMES  # the robot's joint order, re-exported

N_TERMS = 5
N_GENES = 3 * N_TERMS + 4
# Chromosome slices: x = [A1..A5, B1..B5, C1..C5, c_h, c_k, t1, t2]
SL_A = slice(0, 5)
SL_B = slice(5, 10)
SL_C = slice(10, 15)
I_CH, I_CK, I_T1, I_T2 = 15, 16, 17, 18
LEFT, RIGHT = 0, 1  # support-leg codes
# A Fourier term or offset of a joint angle beyond half a turn is no walking pattern, and
# one near float range overflows the velocity and acceleration terms (n * omega * a).
MAX_TERM_RAD = math.pi



class LegTrajectory(NamedTuple):
    """Hip and knee of one leg, unscaled TFS humps split from their offsets.

    The angle is ``offset + R * hump``; derivatives are of the hump only.
    """

    hip_offset: NDArray[np.float64]
    hip: NDArray[np.float64]
    hip_d: NDArray[np.float64]
    hip_dd: NDArray[np.float64]
    knee_offset: NDArray[np.float64]
    knee: NDArray[np.float64]
    knee_d: NDArray[np.float64]
    knee_dd: NDArray[np.float64]
    stance: NDArray[np.bool_]


def _sine_series(
    coef: NDArray[np.float64], omega: NDArray[np.float64], s: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """sum_i a_i sin(i w s) and its first two time derivatives (eq 3.9 without c_f)."""
    # coef (..., 5); omega (...,) ; s (..., T). One sin and one cos per sample: the higher
    # harmonics by the recurrences sin(n x) = 2 cos x sin((n-1) x) - sin((n-2) x) (same for
    # cos), which keeps the GA's population evaluation off five transcendental calls a sample.
    w = omega[..., None]
    x = w * s
    s1, c1 = np.sin(x), np.cos(x)
    two_c1 = 2.0 * c1
    sin_prev, cos_prev = np.zeros_like(x), np.ones_like(x)
    sin_n, cos_n = s1, c1
    pos = np.zeros_like(x)
    vel = np.zeros_like(x)
    acc = np.zeros_like(x)
    for n in range(1, coef.shape[-1] + 1):
        a = coef[..., n - 1, None]
        pos += a * sin_n
        vel += (a * n) * cos_n
        acc -= (a * n * n) * sin_n
        sin_n, sin_prev = two_c1 * sin_n - sin_prev, sin_n
        cos_n, cos_prev = two_c1 * cos_n - cos_prev, cos_n
    return pos, vel * w, acc * (w * w)


def leg_trajectory(
    x: ArrayLike, omega_h: ArrayLike, tau: ArrayLike, c_h: ArrayLike | None = None, c_k: ArrayLike | None = None
) -> LegTrajectory:
    """Right-leg hip (eqs 3.5, 3.10) and knee (eqs 3.6, 3.11) at cycle time ``tau``.

    x: chromosome(s) (..., 19), t1/t2 in seconds at this omega_h. tau: (..., T)
    seconds, any real (taken mod T). Vectorised over the leading axes. The
    left leg is this function at ``tau + Ts``.
    """
    x = np.asarray(x, dtype=float)
    omega_h = np.broadcast_to(np.asarray(omega_h, dtype=float), x.shape[:-1])
    ts = np.pi / omega_h
    period = 2.0 * ts
    tau_c: NDArray[np.float64] = np.mod(np.asarray(tau, dtype=float), period[..., None])
    ch = x[..., I_CH] if c_h is None else np.broadcast_to(np.asarray(c_h, float), x.shape[:-1])
    ck = x[..., I_CK] if c_k is None else np.broadcast_to(np.asarray(c_k, float), x.shape[:-1])
    t1, t2 = x[..., I_T1], x[..., I_T2]
    t5 = t2 + ts

    # eq 3.5 / 3.10: h- (B) on [t0, t3), h+ (A) on [t3, t6), both start at c_h.
    first = tau_c < ts[..., None]
    s_hip = np.where(first, tau_c, tau_c - ts[..., None])
    a = _sine_series(x[..., SL_A], omega_h, s_hip)
    b = _sine_series(x[..., SL_B], omega_h, s_hip)
    hip_pos, hip_d, hip_dd = [np.where(first, bi, ai) for ai, bi in zip(a, b, strict=True)]

    # eq 3.6 / 3.11: knee hump k1 from swing start t5 (mod T) lasting
    # (t6 - t2) + (t1 - t0); locked at c_k for the t2 - t1 left.
    hump_len = period - (t2 - t1)
    omega_k = np.pi / hump_len
    s_knee = np.mod(tau_c - t5[..., None], period[..., None])
    in_hump = s_knee < hump_len[..., None]
    k = _sine_series(x[..., SL_C], omega_k, s_knee)
    knee_pos, knee_d, knee_dd = [np.where(in_hump, ki, 0.0) for ki in k]

    stance = (tau_c >= t2[..., None]) & (tau_c < t5[..., None])
    shape = tau_c.shape
    return LegTrajectory(
        np.broadcast_to(ch[..., None], shape), hip_pos, hip_d, hip_dd,
        np.broadcast_to(ck[..., None], shape), knee_pos, knee_d, knee_dd, stance,
    )


class JointTrajectories(NamedTuple):
    """Planned joints in JOINT_NAMES order: arrays (..., 6, T)."""

    q: NDArray[np.float64]
    qd: NDArray[np.float64]
    qdd: NDArray[np.float64]
    phase: NDArray[np.float64]  # gait phase t / T in [0, 1), (..., T)
    support: NDArray[np.int_]  # LEFT or RIGHT, (..., T)


def _scaled(
    leg: LegTrajectory, r_stance: ArrayLike, r_swing: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Hip and knee as (3, ...) [pos, vel, acc], R chosen by the leg's phase."""
    rs = np.asarray(r_stance, float)[..., None]
    rw = np.asarray(r_swing, float)[..., None]
    r = np.where(leg.stance, rs, rw)
    hip = np.stack([leg.hip_offset + r * leg.hip, r * leg.hip_d, r * leg.hip_dd])
    knee = np.stack([leg.knee_offset + r * leg.knee, r * leg.knee_d, r * leg.knee_dd])
    return hip, knee


def sagittal_trajectories(
    x: ArrayLike,
    omega_h: ArrayLike,
    t: ArrayLike,
    r_stance: ArrayLike = 1.0,
    r_swing: ArrayLike = 1.0,
    slope_rad: float = 0.0,
    c_h: ArrayLike | None = None,
    c_k: ArrayLike | None = None,
) -> JointTrajectories:
    """All six joints, analytic velocities and accelerations, at times ``t`` (eqs 3.5-3.11).

    x (..., 19) with t1, t2 in seconds at this omega_h; t (T,) or (..., T) seconds.
    """
    x = np.asarray(x, dtype=float)
    t = np.asarray(t, dtype=float)
    omega_h = np.broadcast_to(np.asarray(omega_h, dtype=float), x.shape[:-1])
    ts = np.pi / omega_h
    t = np.broadcast_to(t, x.shape[:-1] + t.shape[-1:])
    right = leg_trajectory(x, omega_h, t, c_h, c_k)
    left = leg_trajectory(x, omega_h, t + ts[..., None], c_h, c_k)
    joints = []
    for leg in (left, right):
        hip, knee = _scaled(leg, r_stance, r_swing)
        # Sole parallel to the terrain: foot pitch h + k + a = -slope (toe-down positive).
        ankle = np.stack([-(hip[0] + knee[0]) - slope_rad, -(hip[1] + knee[1]), -(hip[2] + knee[2])])
        joints += [hip, knee, ankle]
    arr = np.stack(joints, axis=-2)  # (3, ..., 6, T)
    phase = np.mod(t / (2.0 * ts[..., None]), 1.0)
    support = np.where(right.stance, RIGHT, LEFT)
    return JointTrajectories(arr[0], arr[1], arr[2], phase, support)


def foot_position(
    hip: ArrayLike, knee: ArrayLike, l1: float, l2: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Ankle relative to the hip, trunk upright (eqs 5.7-5.8 per leg, reading notes section 1)."""
    h = np.asarray(hip, float)
    hk = h + np.asarray(knee, float)
    return -(l1 * np.sin(h) + l2 * np.sin(hk)), -(l1 * np.cos(h) + l2 * np.cos(hk))


@dataclass(frozen=True)
class TfsPattern:
    """A TFS pattern and its online parameters.

    ``chromosome`` holds t1, t2 in seconds at ``design_omega_h_rad_s`` (the
    frequency it was optimised for; defaults to ``omega_h_rad_s``). ``c_h`` /
    ``c_k`` None means "the chromosome's value".
    """

    chromosome: NDArray[np.float64]
    omega_h_rad_s: float
    R_I: float = 1.0
    R_II: float = 1.0
    c_h: float | None = None
    c_k: float | None = None
    design_omega_h_rad_s: float | None = field(default=None)

    def __post_init__(self) -> None:
        x = np.asarray(self.chromosome, dtype=float).reshape(-1)
        if x.size != N_GENES or not np.all(np.isfinite(x)):
            raise ValueError(f"chromosome must be {N_GENES} finite numbers, got {x.size}")
        terms = x[:I_T1]
        if np.any(np.abs(terms) > MAX_TERM_RAD):
            worst = int(np.argmax(np.abs(terms)))
            raise ValueError(f"TFS coefficients and offsets must be within +-pi rad, got x{worst} = {terms[worst]:g}")
        if not (math.isfinite(self.omega_h_rad_s) and self.omega_h_rad_s > 0):
            raise ValueError("omega_h_rad_s must be > 0")
        ts = math.pi / (self.design_omega_h_rad_s or self.omega_h_rad_s)
        if not 0.0 <= x[I_T1] < x[I_T2] < ts:
            raise ValueError(f"need 0 <= t1 < t2 < Ts = {ts:.4f} s, got t1={x[I_T1]}, t2={x[I_T2]}")
        x.setflags(write=False)
        object.__setattr__(self, "chromosome", x)
        if self.design_omega_h_rad_s is None:
            object.__setattr__(self, "design_omega_h_rad_s", float(self.omega_h_rad_s))

    @property
    def step_period_s(self) -> float:
        """Ts = pi / omega_h."""
        return math.pi / self.omega_h_rad_s

    @property
    def cycle_period_s(self) -> float:
        """T = 2 Ts."""
        return 2.0 * self.step_period_s

    def effective_chromosome(self) -> NDArray[np.float64]:
        """Chromosome at the current omega_h: t1, t2 kept as fractions of Ts."""
        x = np.array(self.chromosome)
        scale = float(self.design_omega_h_rad_s) / self.omega_h_rad_s  # type: ignore[arg-type]
        x[[I_T1, I_T2]] *= scale
        if self.c_h is not None:
            x[I_CH] = self.c_h
        if self.c_k is not None:
            x[I_CK] = self.c_k
        return x

    def with_changes(self, **changes: float | None) -> TfsPattern:
        """Online change of omega_h_rad_s, R_I, R_II, c_h, c_k (phase is kept by the caller's clock)."""
        allowed = {"omega_h_rad_s", "R_I", "R_II", "c_h", "c_k"}
        bad = set(changes) - allowed
        if bad:
            raise ValueError(f"cannot change {sorted(bad)} online; allowed: {sorted(allowed)}")
        return replace(self, **changes)  # type: ignore[arg-type]

    def at_time(self, t: ArrayLike, slope_rad: float = 0.0) -> JointTrajectories:
        """Joints at times t (s) since the cycle start, at the current parameters."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return sagittal_trajectories(
            self.effective_chromosome(), self.omega_h_rad_s, t, self.R_I, self.R_II, slope_rad
        )

    def at_phase(self, phase: ArrayLike, slope_rad: float = 0.0) -> JointTrajectories:
        """Joints at gait phase(s) in [0, 1) (velocities are d/dt at the current omega_h)."""
        return self.at_time(np.asarray(phase, dtype=float) * self.cycle_period_s, slope_rad)


@dataclass
class TfsClock:
    """Phase-continuous player: the state is the gait phase, not the time."""

    pattern: TfsPattern
    phase: float = 0.0

    def advance(self, dt: float) -> None:
        """Move the phase on by dt at the current omega_h."""
        self.phase = (self.phase + dt * self.pattern.omega_h_rad_s / (2.0 * math.pi)) % 1.0

    def change(self, **changes: float | None) -> None:
        """Apply an online parameter change; the phase is unchanged."""
        self.pattern = self.pattern.with_changes(**changes)

    def sample(self, slope_rad: float = 0.0) -> JointTrajectories:
        """Joints at the current phase, arrays (6, 1)."""
        return self.pattern.at_phase(self.phase, slope_rad)

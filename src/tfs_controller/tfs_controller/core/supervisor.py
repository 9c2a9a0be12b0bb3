"""High-level motion adjustment (thesis ch. 5): decisions at gait events, as pattern parameter changes.

Pure core (no rclpy): the in-process episode and the ROS node ``/tfs_supervisor``
feed it the same events and apply what it returns to ``/tfs_pattern_gen``'s
parameters (``omega_h_rad_s``, ``R_I``, ``R_II``, ``c_h_rad``, ``c_k_rad``).

Events (``GaitEventDetector``), from sensed joint angles and the IMU only:
- touch-down: the stance leg changed (the caller's support tracker says so);
- mid-stance: X = 0, the trunk CG passing over the stance ankle (X from the
  stance leg's kinematics and the trunk pitch, thesis 5.1.1 "center line").

Modes:
- stride frequency (5.1): ``omega_h_rad_s`` is a plain, instantaneous
  parameter change (t1, t2 follow as fractions of Ts, TfsPattern); the
  supervisor only keeps track of it (``observe``).
- step length method 1 (5.2.2): a requested scale R is applied as
  ``R_I = R_II = R`` at the next X = 0 (default) or touch-down, with the
  stance phase-shift function (5.2.1).
- step length method 2 (5.2.2): ``step_length_m`` S0 for ``fixed_steps``
  steps, from the next touch-down. Each constrained step: at its touch-down
  ``R_I = R_II = R_I'`` (method 1 with the phase shift); at its X = 0,
  ``R_II = R_II'`` from the look-up table (eqs 5.7-5.15). S0 is first divided
  by k = sensed / planned step length of the steady steps walked at the scale
  nearest R(S0) (this robot steps ~5 % longer than the kinematic plan).
  ``M2_RAMP`` 1: R_I' = R(S0 / k) from the first step (default); < 1: R_I'
  goes gradually from the scale in force (table 5.5's 1.25 ... 0.9), which
  falls here: R_II' far below R_I' at X = 0 throws the swing foot down. After the last step the scale is R_I = R_II;
  a scale requested meanwhile waits for the end ("walk until R_I = R_II").
- slope adaptation (5.3): at each touch-down the slope is sensed (eq 5.18,
  steps under SLOPE_MIN_STEP_M ignored); at the next X = 0, when the stance
  sole (foot flat) agrees within SLOPE_AGREE_DEG and the change exceeds
  ``SLOPE_CHANGE_DEG``, c_h, c_k from the cubic regressions (eqs 5.16-5.17)
  and the swing sole's slope, with the phase shift.
- phase shift (5.2.1), ``PHASE_SHIFT_MODE`` "relative" (default): the
  controller's time + s_t(new pattern) - s_t(old pattern) at the sensed P_t;
  "absolute" (s_t as printed) jumps ~0.1 s back on every change because the
  real stance posture trails the plan, and trips the robot.

The phase shift is no pattern parameter: ``phase_shift_s`` holds it after a
decision (time since the stance touch-down at which the controller should
continue, None = keep the phase).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tfs_controller.core.slope_adaptation import FLAT_BAND_DEG, SlopeModel, sensed_slope
from tfs_controller.core.step_length import (
    LegGeometry,
    Method2Table,
    PhaseShift,
    StepKinematics,
    ankle_from_hip,
    equal_scale_for_step_length,
    stance_phase_value,
)
from tfs_controller.core.stride_state import StrideState
from tfs_pattern_gen.core.tfs import I_CH, I_CK, TfsPattern

PATTERN_PARAMS = ("omega_h_rad_s", "R_I", "R_II", "c_h_rad", "c_k_rad")
_TO_PATTERN = {"omega_h_rad_s": "omega_h_rad_s", "R_I": "R_I", "R_II": "R_II", "c_h_rad": "c_h", "c_k_rad": "c_k"}
SLOPE_CHANGE_DEG = 2.5  # re-adapt c_h, c_k when the sensed slope moves this much (flat noise ~1 deg)
SLOPE_MIN_STEP_M = 0.15  # eq 5.18 is trusted only on a real step (a stumble gives nonsense slopes)
SLOPE_AGREE_DEG = 3.0  # a new slope needs two consecutive touch-downs agreeing this well
# Largest change of c_h / c_k at one X = 0 (rad): a slope's posture is reached over a few steps,
# since a jump of the whole posture in one stance throws the robot off its limit cycle (undulating
# terrain 1 rolled back after c_k 0.25 -> 0.40 at once). Chosen from a scan of c_h 0.05 / 0.1 /
# 0.15 x c_k 0.1 / 0.2 over the three undulating terrains: only (0.05, 0.2) walked all three
# (c_h steps of 0.1 and more fell on terrain 3, downhill; c_k 0.1 fell there late).
POSTURE_STEP_RAD = (0.05, 0.2)
# Downhill (the slope left or the slope sensed steeper down than FLAT_BAND_DEG) c_h moves at most
# POSTURE_STEP_DOWN_RAD per X = 0 and c_k moves in proportion, so both genes reach the new slope's
# posture at the same X = 0, along the straight line between the two slopes' walked postures.
# With the uphill rule c_k (0.2 a step) arrived 4-5 steps before c_h: coming off -15 onto -5 the
# knees straightened (c_k 0.3 -> 0.0 in two steps) while c_h still held the -15 posture, the robot
# stalled (trunk speed below zero within a step) and tripped; undulating terrain 3 fell from v0 0.7
# and 1.0. Proportional, c_h 0.035 / 0.04 / 0.045: terrain 3 walks through from every v0 0.6-1.0 in
# steps of 0.05, 0.04 also in steps of 0.025 (c_h 0.03 and 0.05: one fall in five). Uphill the rule
# above stays: proportional there too (c_h 0.035, 0.045) fell on terrain 2 at its start on +15, where
# presumably the knee must bend early for toe clearance; terrains 1 and 2 run exactly as before.
POSTURE_STEP_DOWN_RAD = 0.04
HIP, KNEE = 0, 1
M2_MEASURED_POSTURE = "planned"  # method 2 at X = 0: "lag" (stance behind the clock), "offset" or "planned"
M2_RAMP = 1.0  # method 2: R_I' goes this fraction of the way from the scale in force to R(S0) on the first step
M2_CALIBRATE = True  # method 2: table target S0 / k, k = sensed / planned step length of the steady steps before
PHASE_SHIFT_MODE = "relative"  # "absolute": s_t of 5.2.1 as printed; "relative": s_t(new) - s_t(old) added
STEADY_STEPS = 3  # touch-downs after a pattern change before a step counts as steady (calibration)
M2_FEEDBACK_GAIN = 0.0  # method 2: table target += gain * (S0 - sensed step), per constrained step


def to_pattern_changes(params: dict[str, float]) -> dict[str, float]:
    """Pattern-generator parameter names -> ``TfsPattern.with_changes`` keywords."""
    return {_TO_PATTERN[k]: float(v) for k, v in params.items() if k in _TO_PATTERN}


def apply_params(pattern: TfsPattern, params: dict[str, float]) -> TfsPattern:
    """What ``/tfs_pattern_gen`` does with accepted parameter changes."""
    changes = to_pattern_changes(params)
    return pattern.with_changes(**changes) if changes else pattern  # type: ignore[arg-type]


@dataclass(frozen=True)
class GaitEvent:
    """A gait event and what the robot senses then (joint angles in JOINT_NAMES order)."""

    kind: Literal["touchdown", "midstance"]
    time_s: float
    stance: int  # LEFT 0 / RIGHT 1: the stance leg (at a touch-down: the leg that just landed)
    joint_position_rad: tuple[float, ...]
    imu_pitch_rad: float
    since_touchdown_s: float  # time since the stance leg's touch-down (0 at a touch-down)
    step_period_s: float | None = None  # at a touch-down: the measured duration of the step just ended
    landing_sole_rad: float | None = None  # at X = 0: slope under the stance foot, read flat after landing
    # 3D, at a touch-down: the rolling state of 6.3.1 (CoMModel.rolling_state), the balance agent's input
    rolling_theta_rad: float | None = None
    rolling_theta_dot_rad_s: float | None = None
    # Planar, at a touch-down of a controller with stride sensing: the stride agent's input (5.1.1)
    stride: StrideState | None = None

    def leg(self, leg: int) -> tuple[float, float]:
        """(hip, knee) of a leg."""
        q = self.joint_position_rad
        return q[3 * leg + HIP], q[3 * leg + KNEE]


class GaitEventDetector:
    """Turns per-tick sensed state into touch-down and X = 0 events."""

    def __init__(self, geo: LegGeometry, trunk_com_m: float) -> None:
        self.geo = geo
        self.trunk_com_m = trunk_com_m
        self._stance: int | None = None
        self._td_time: float | None = None
        self._prev_x: float | None = None
        self._mid_done = False

    def com_x(self, q: NDArray[np.float64], stance: int, pitch: float) -> float:
        """X: trunk CG ahead of the stance ankle (m), from joint angles and the IMU pitch."""
        ax, _ = ankle_from_hip(q[3 * stance + HIP], q[3 * stance + KNEE], self.geo, pitch)
        return float(self.trunk_com_m * math.sin(pitch) - ax)

    def update(self, time_s: float, stance: int, joint_pos: ArrayLike, pitch: float,
               landing_sole_rad: float | None = None) -> GaitEvent | None:
        """A touch-down or X = 0 event at this tick, or None (``landing_sole_rad``: the controller's)."""
        q = np.asarray(joint_pos, float)
        qt = tuple(float(v) for v in q[:6])  # the sagittal joints (a 3D robot's come first)
        if self._stance is None:
            self._stance, self._td_time = stance, time_s
        if stance != self._stance:
            period = None if self._td_time is None else time_s - self._td_time
            self._stance, self._td_time, self._prev_x, self._mid_done = stance, time_s, None, False
            return GaitEvent("touchdown", time_s, stance, qt, pitch, 0.0, period)
        x = self.com_x(q, stance, pitch)
        prev, self._prev_x = self._prev_x, x
        if not self._mid_done and prev is not None and prev < 0.0 <= x:
            self._mid_done = True
            since = 0.0 if self._td_time is None else time_s - self._td_time
            return GaitEvent("midstance", time_s, stance, qt, pitch, since, landing_sole_rad=landing_sole_rad)
        return None


@dataclass
class SupervisorState:
    """What the supervisor knows and decided (for logs and tests)."""

    slope_rad: float = 0.0
    step_lengths_m: list[float] = field(default_factory=list)  # sensed at each touch-down
    slopes_rad: list[float] = field(default_factory=list)  # sensed at each touch-down (eq 5.18)
    method2_log: list[tuple] = field(default_factory=list)  # at each constrained X = 0: t, t0, dx, dz, S0', entry
    sole_slopes_rad: list[float] = field(default_factory=list)  # stance sole pitch at each X = 0
    decisions: list[tuple[float, str, dict[str, float]]] = field(default_factory=list)
    method2_steps: list[int] = field(default_factory=list)  # touch-downs (indices) ending a constrained step


SUPERVISOR_PARAMS: dict[str, object] = {
    "step_scale": math.nan,  # method 1: requested R (NaN: none)
    "step_scale_at": "midstance",  # or "touchdown"
    "step_length_m": 0.0,  # method 2: S0 (0: off)
    "fixed_steps": 5,  # method 2: number of constrained steps
    "phase_shift": True,  # stance phase-shift function (5.2.1) with R and c changes
    "slope_adaptation": True,  # c_h, c_k from the sensed slope (5.3)
}


class Supervisor:
    """Decisions at gait events: ``on_touchdown`` / ``on_midstance`` -> ``{param: value}``."""

    def __init__(self, pattern: TfsPattern, geo: LegGeometry, slope_model: SlopeModel | None = None,
                 slope_rad: float = 0.0) -> None:
        self.geo = geo
        self.base = pattern  # the basic pattern (its c_h, c_k are the flat values)
        self._posture_target: tuple[float, float] | None = None  # a slope's (c_h, c_k) still to reach
        self._posture_downhill = False  # the posture change under way is to or from a downhill slope
        self.pattern = pattern
        self.slope_model = slope_model
        self.params: dict[str, object] = dict(SUPERVISOR_PARAMS)
        self.state = SupervisorState(slope_rad=slope_rad)
        self.phase_shift_s: float | None = None
        self._pending_scale: float | None = None
        self._m2_left = 0  # constrained steps still to come
        self._m2_plan: list[float] = []  # R_I' of the constrained steps
        self._m2_target = 0.0  # S0 fed to the table, corrected by the measured steps
        self._td_shift_s = 0.0  # phase shift applied at the last touch-down (controller time - since TD)
        self._td_slope: float | None = None  # eq 5.18 at the last touch-down (None: no real step)
        self._td_before: float | None = None  # eq 5.18 at the touch-down before (None: no real step)
        self._m2_started = False  # method 2: its first touch-down has come
        self._since_change = 0  # touch-downs since the last pattern change
        self._steady: list[tuple[float, float]] = []  # (R, sensed / planned step length) of steady steps
        self._kin_cache: dict[tuple[float, float, float], tuple[StepKinematics, Method2Table]] = {}

    # --- parameters ------------------------------------------------------------

    def set(self, name: str, value: object) -> None:
        """Set one of the supervisor's own parameters (SUPERVISOR_PARAMS)."""
        if name not in SUPERVISOR_PARAMS:
            raise KeyError(f"unknown supervisor parameter {name!r} (known: {', '.join(SUPERVISOR_PARAMS)})")
        self.params[name] = value
        if name == "step_scale" and isinstance(value, int | float) and math.isfinite(value):
            self._pending_scale = float(value)
        elif name == "step_length_m" and float(value) > 0.0:  # type: ignore[arg-type]
            self._start_method2(float(value))  # type: ignore[arg-type]

    def observe(self, params: dict[str, float]) -> None:
        """Pattern parameter changes made by others (e.g. an omega_h change): keep the pattern in step."""
        self.pattern = apply_params(self.pattern, params)
        self._since_change = 0

    # --- helpers ---------------------------------------------------------------

    def _kin(self) -> tuple[StepKinematics, Method2Table]:
        x = self.pattern.effective_chromosome()
        key = (round(self.pattern.omega_h_rad_s, 4), round(float(x[I_CH]), 4), round(float(x[I_CK]), 4))
        if key not in self._kin_cache:
            kin = StepKinematics(self.pattern.with_changes(R_I=1.0, R_II=1.0), self.geo)
            self._kin_cache[key] = (kin, Method2Table(kin, self.state.slope_rad))
        return self._kin_cache[key]

    def _decide(self, ev: GaitEvent, changes: dict[str, float], shift: bool) -> dict[str, float]:
        changes = {k: v for k, v in changes.items() if k in PATTERN_PARAMS}
        self.phase_shift_s = None
        if not changes:
            return changes
        hip, knee = ev.leg(ev.stance)
        p_t = float(stance_phase_value(hip, knee, self.geo, ev.imu_pitch_rad))
        kin_old, r_old = self._kin()[0], self.pattern.R_I
        self.pattern = apply_params(self.pattern, changes)
        self._since_change = 0
        if shift and self.params["phase_shift"]:
            kin, _ = self._kin()
            s_new = PhaseShift(kin, self.pattern.R_I)(p_t)
            if PHASE_SHIFT_MODE == "relative":
                # Only the phase difference the pattern change makes at this stance posture: the
                # robot's tracking lag (its posture trails the plan by ~0.1 s) is no reason to jump.
                u_now = ev.since_touchdown_s + (self._td_shift_s if ev.kind == "midstance" else 0.0)
                s_new = float(np.clip(u_now + s_new - PhaseShift(kin_old, r_old)(p_t), 0.0, kin.ts))
            self.phase_shift_s = s_new
        self.state.decisions.append((ev.time_s, ev.kind, dict(changes)))
        return changes

    def _start_method2(self, s0: float) -> None:
        kin, _ = self._kin()
        k = self._step_ratio(kin, s0) if M2_CALIBRATE else 1.0
        r_eq = equal_scale_for_step_length(kin, s0 / k, self.state.slope_rad) or self.pattern.R_I
        n = max(int(self.params["fixed_steps"]), 1)  # type: ignore[call-overload]
        r0 = self.pattern.R_I
        first = M2_RAMP if n > 1 else 1.0
        self._m2_plan = [r0 + (r_eq - r0) * (first + (1.0 - first) * k / max(n - 1, 1)) for k in range(n)]
        self._m2_left = n
        self._m2_target = s0 / k

    def _step_ratio(self, kin: StepKinematics, s0: float) -> float:
        """k = sensed / planned step length of the steady steps walked at the scale nearest R(S0).

        Steady: equal scales and no pattern change for STEADY_STEPS touch-downs. 1 when unknown.
        """
        r0 = equal_scale_for_step_length(kin, s0, self.state.slope_rad) or 1.0
        if not self._steady:
            return 1.0
        near = min(abs(r - r0) for r, _ in self._steady)
        ks = [k for r, k in self._steady[-12:] if abs(r - r0) <= near + 0.05]
        return float(np.median(ks)) if ks else 1.0

    def _record_steady(self) -> None:
        self._since_change += 1
        p = self.pattern
        if self._since_change <= STEADY_STEPS or not np.isclose(p.R_I, p.R_II):
            return
        kin, _ = self._kin()
        land = kin.natural_landing(p.R_I, p.R_II, self.state.slope_rad, after_u=0.3 * kin.ts)
        if land is not None and land[1] > 0.05:
            k = self.state.step_lengths_m[-1] / land[1]
            if 0.75 < k < 1.25:
                self._steady.append((p.R_I, k))

    # --- events ----------------------------------------------------------------

    def on_touchdown(self, ev: GaitEvent) -> dict[str, float]:
        """Touch-down of ``ev.stance``: measure, adapt to the slope, method 1 / method 2 updates."""
        front, rear = ev.leg(ev.stance), ev.leg(1 - ev.stance)
        xf, _ = ankle_from_hip(*front, self.geo, ev.imu_pitch_rad)
        xr, _ = ankle_from_hip(*rear, self.geo, ev.imu_pitch_rad)
        self.state.step_lengths_m.append(float(xf - xr))
        self._record_steady()
        alpha = sensed_slope(*rear, *front, ev.imu_pitch_rad, self.geo)
        self.state.slopes_rad.append(alpha)
        changes: dict[str, float] = {}
        # Eq 5.18 of this touch-down and the one before, each only from a real step.
        recent = [a if length >= SLOPE_MIN_STEP_M else None
                  for length, a in zip(self.state.step_lengths_m[-2:], self.state.slopes_rad[-2:], strict=True)]
        self._td_before = recent[0] if len(recent) == 2 else None
        self._td_slope = recent[-1]
        if self._m2_left > 0:
            if self.state.method2_steps and self.state.method2_steps[-1] == len(self.state.step_lengths_m) - 1:
                # a constrained step just ended: correct the target (feedback)
                s0 = float(self.params["step_length_m"])  # type: ignore[arg-type]
                self._m2_target += M2_FEEDBACK_GAIN * (s0 - self.state.step_lengths_m[-1])
            r = self._m2_plan[len(self._m2_plan) - self._m2_left]
            changes.update(R_I=r, R_II=r)  # method 1 part of method 2, before X = 0
            self.state.method2_steps.append(len(self.state.step_lengths_m))
            self._m2_started = True
        elif self._pending_scale is not None and self.params["step_scale_at"] == "touchdown":
            changes.update(R_I=self._pending_scale, R_II=self._pending_scale)
            self._pending_scale = None
        out = self._decide(ev, changes, shift=True)
        self._td_shift_s = self.phase_shift_s or 0.0
        return out

    def _slope_changes(self, ev: GaitEvent) -> dict[str, float]:
        """At X = 0: c_h, c_k and the sole's slope for a new slope, from the readings (in this order).

        (1) The controller's landing reading (``ev.landing_sole_rad``): the stance sole's pitch
        the first tick all its switches were closed after landing. The sole then lies on the
        surface, so this is the slope under the foot, and on level ground it reads level
        whatever the gait does. Eq 5.18 at the first contact reads the ankles with the foot
        still heel- or toe-down (+-5 deg on flat after a scale change or a push), and at X = 0
        the stance foot may already rock on its heel. Without a landing reading: (2) the mean of
        eq 5.18 and the sole at X = 0 when they agree; or (3), when the stance foot rocks on its
        heel uphill (toe downhill), its sole turned *beyond* the slope eq 5.18 reads, as while
        the posture is still the flat one on a slope: the mean of the last two touch-downs'
        eq 5.18, when they agree (on level ground after a push the sole stays level: no (3)).
        """
        q = ev.joint_position_rad
        sole = -(ev.imu_pitch_rad + sum(q[3 * ev.stance: 3 * ev.stance + 3]))
        self.state.sole_slopes_rad.append(sole)
        td, self._td_slope = self._td_slope, None
        if not self.params["slope_adaptation"] or self.slope_model is None:
            return {}
        current = self.state.slope_rad
        before = self._td_before

        def deg(a: float) -> float:
            return abs(math.degrees(a))
        if ev.landing_sole_rad is not None:
            if deg(ev.landing_sole_rad - current) <= SLOPE_CHANGE_DEG:
                return {}
            alpha = ev.landing_sole_rad
        elif td is None:
            return {}
        elif deg(sole - td) <= SLOPE_AGREE_DEG and deg(sole - current) > SLOPE_CHANGE_DEG:
            alpha = 0.5 * (sole + td)
        elif (before is not None and deg(td - before) <= SLOPE_AGREE_DEG and (sole - td) * td > 0
              and deg(0.5 * (td + before) - current) > SLOPE_CHANGE_DEG):
            alpha = 0.5 * (td + before)
        else:
            return {}
        self.state.slope_rad = alpha
        offsets = self.slope_model.offsets(alpha)
        x = self.base.effective_chromosome()
        self._posture_target = offsets if offsets is not None else (float(x[I_CH]), float(x[I_CK]))
        self._posture_downhill = min(alpha, current) < -math.radians(FLAT_BAND_DEG)
        return self._posture_step()

    def _posture_step(self) -> dict[str, float]:
        """The next step of c_h, c_k toward the slope's posture (at most POSTURE_STEP_RAD each; downhill
        both in proportion, c_h at most POSTURE_STEP_DOWN_RAD)."""
        if self._posture_target is None:
            return {}
        x = self.pattern.effective_chromosome()
        now = (float(x[I_CH]), float(x[I_CK]))
        if self._posture_downhill:
            limits = (POSTURE_STEP_DOWN_RAD, POSTURE_STEP_RAD[1])
            n = max(abs(t - c) / d for c, t, d in zip(now, self._posture_target, limits, strict=True))
            f = 1.0 if n <= 1.0 else 1.0 / n
            new = tuple(c + f * (t - c) for c, t in zip(now, self._posture_target, strict=True))
        else:
            new = tuple(c + float(np.clip(t - c, -d, d))
                        for c, t, d in zip(now, self._posture_target, POSTURE_STEP_RAD, strict=True))
        if all(abs(t - n) < 1e-9 for t, n in zip(self._posture_target, new, strict=True)):
            self._posture_target = None
        if all(abs(a - b) < 1e-9 for a, b in zip(now, new, strict=True)):
            return {}
        return {"c_h_rad": new[0], "c_k_rad": new[1]}

    def on_midstance(self, ev: GaitEvent) -> dict[str, float]:
        """X = 0: method 1 (default instant) or method 2's swing scale from the look-up table."""
        changes = self._slope_changes(ev) or self._posture_step()
        if changes:  # a slope change: c_h, c_k with the phase shift; a pending R waits a step
            return self._decide(ev, changes, shift=True)
        if self._m2_left > 0 and self._m2_started:
            kin, table = self._kin()
            u = min(ev.since_touchdown_s + self._td_shift_s, kin.ts)  # the controller's time in the stance
            t0 = float(kin.step_time(u))
            hip, knee = ev.leg(ev.stance)
            dx = dz = lag = 0.0
            if M2_MEASURED_POSTURE == "offset":
                dx, dz = table.stance_offset(self.pattern.R_I, u, hip, knee, ev.imu_pitch_rad)
            elif M2_MEASURED_POSTURE == "lag":
                lag = table.stance_lag(self.pattern.R_I, u, hip, knee, ev.imu_pitch_rad)
                dx = lag
            entry = table.lookup(self._m2_target, self.pattern.R_I, t0, 0.0, 0.0, lag)
            self.state.method2_log.append((ev.time_s, t0, dx, dz, self._m2_target, entry))
            self._m2_left -= 1
            r_ii = self.pattern.R_I if entry is None or self._m2_left == 0 else entry.r_ii
            changes.update(R_II=r_ii)
            if self._m2_left == 0:
                self.params["step_length_m"] = 0.0
                self._m2_started = False
            return self._decide(ev, changes, shift=False)
        if self._m2_left == 0 and self._pending_scale is not None and self.params["step_scale_at"] == "midstance":
            changes.update(R_I=self._pending_scale, R_II=self._pending_scale)
            self._pending_scale = None
        return self._decide(ev, changes, shift=True)

    @property
    def slope_rad(self) -> float:
        """The slope the swing sole should follow (sensed, eq 5.18)."""
        return self.state.slope_rad

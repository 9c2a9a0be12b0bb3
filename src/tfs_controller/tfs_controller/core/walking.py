"""Sagittal walking controller: top-down reaction torques (thesis section 4.1).

Stance leg, eq 4.3, in world coordinates. Every stance torque is written as
the reaction it applies to the link *above* the joint, because that link is
the one it moves when the foot is on the ground:

- hip: holds the trunk pitch (world, from the IMU) upright, minus the swing
  hip's torque, whose reaction also acts on the trunk;
- knee: drives the stance *hip* angle to the pattern (theta_2 = theta_1 +
  q_11 in the thesis: with the trunk upright the hip angle is the thigh's
  world angle);
- ankle: drives the stance *knee* angle to the pattern (theta_3 = theta_2 + q_12).

Swing leg, eq 4.4: joint PD to the pattern (hip, knee, ankle).

Signs (mujoco_bridge conventions, reading-notes section 1): a positive joint
torque turns the child link by +y and the parent by -y; +y pitch of the trunk
is a forward lean, of a thigh/shank a backward swing of its lower end. So
the reaction on the upper link is minus the joint torque, and the joint
torque is minus the thesis's reaction PD (``tau = -tau'``):

    tau_hip_st   =  Kp1 pitch + Kd1 pitch_rate - tau_hip_sw          (eq 4.3, line 1)
    tau_knee_st  = -(Kp2 (q^_hip - q_hip) + Kd2 (qd^_hip - qd_hip))  (eq 4.3, line 2)
    tau_ankle_st = -(Kp3 (q^_knee - q_knee) + Kd3 (qd^_knee - qd_knee))  (eq 4.3, line 3)

Pattern phase and touch-down (thesis 4.1, 4.4: "the initial CG magnitude for
the subsequent step" and the constraint t_d = t2). The pattern's timeline is
played by its phase; the stance leg is decided by the contact switches
(core.support), never by the clock. At each touch-down the phase is reset to
that leg's planned touch-down (t2 for the right foot, t5 = t2 + Ts for the
left), so every step starts from the pattern's touch-down posture whatever
the step's actual duration. If the swing foot has not landed when the phase
reaches its planned touch-down, the phase waits there (the swing leg holds its
landing posture) until it does. This is our reading of the thesis, which
gives the touch-down constraint but not the rule for a late or early foot.

Inputs are only what a robot senses: joint angles and rates, IMU orientation
and gyro, the eight contact switches; plus the pattern.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tfs_controller.core.gains import WalkingGains
from tfs_controller.core.imu import pitch_from_quaternion
from tfs_controller.core.standing import StandingController, StandingGains
from tfs_controller.core.support import FOOT_SWITCHES, LEFT, RIGHT, SupportConfig, SupportTracker
from tfs_pattern_gen.core.tfs import I_T2, TfsPattern

HIP, KNEE, ANKLE = 0, 1, 2
PHASE_SAMPLES = 4096  # pattern table resolution: 0.35 ms of a 1.44 s cycle
# A toe-only swing-foot contact is a touch-down only from this fraction of the planned swing
# (supervisor request b: uphill the toe stubs the slope early; undulating 1-3 walk 2-9 s longer).
TOE_ONLY_FROM = 0.8
# After a touch-down, the first tick within this window at which every switch of the new stance
# foot is closed gives the slope under it: the sole lies on the surface, its pitch (IMU pitch plus
# the leg's joint angles) is the surface's (the thesis's loosened-ankle slope reading, 5.3).
FLAT_FOOT_WINDOW_S = 0.2


def leg_slice(leg: int) -> slice:
    """Joint indices of a leg in JOINT_NAMES order (left 0-2, right 3-5)."""
    return slice(3 * leg, 3 * leg + 3)


def touchdown_phase(pattern: TfsPattern, leg: int) -> float:
    """Planned touch-down phase of ``leg``: t2 / T (right) or (t2 + Ts) / T (left)."""
    t2 = float(pattern.effective_chromosome()[I_T2])
    phase = t2 / pattern.cycle_period_s
    return phase if leg == RIGHT else (phase + 0.5) % 1.0


class PatternTable:
    """The pattern sampled once over its phase; linear interpolation per tick.

    Evaluating the TFS costs ~150 us a call, four times a physics tick, so
    the controller reads a table instead (rebuilt on any pattern change).
    """

    def __init__(self, pattern: TfsPattern, slope_rad: float = 0.0, samples: int = PHASE_SAMPLES) -> None:
        self.pattern = pattern
        self.slope_rad = slope_rad
        grid = np.arange(samples + 1) / samples
        traj = pattern.at_phase(grid[:-1], slope_rad)
        # Append phase 1 = phase 0 so interpolation wraps.
        self._q = np.concatenate([traj.q, traj.q[:, :1]], axis=1)
        self._qd = np.concatenate([traj.qd, traj.qd[:, :1]], axis=1)
        # One row per sample, q then qd: a tick interpolates one 12-vector (the same arithmetic).
        self._rows = np.ascontiguousarray(np.concatenate([self._q, self._qd]).T)
        self._n = samples

    def sample(self, phase: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        x = (phase % 1.0) * self._n
        i = min(int(x), self._n - 1)
        f = x - i
        row = self._rows[i] * (1.0 - f) + self._rows[i + 1] * f
        return row[:6], row[6:]


class WalkingController:
    """Torques for the six joints (JOINT_NAMES order) from sensed state and the pattern."""

    def __init__(
        self,
        pattern: TfsPattern,
        gains: WalkingGains,
        *,
        stance: int = RIGHT,
        phase: float | None = None,
        slope_rad: float = 0.0,
        pitch_setpoint_rad: float = 0.0,
        torque_limits_nm: ArrayLike | None = None,
        support: SupportConfig | None = None,
        standing: StandingController | None = None,
        mode: Literal["walk", "stand"] = "walk",
        ankle_budget_nm: tuple[float, float] | None = None,
        ankle_budget_for: Callable[[float], tuple[float, float] | None] | None = None,
    ) -> None:
        self.pitch_setpoint_rad = pitch_setpoint_rad
        # Stance-ankle torque budget (lo <= 0 <= hi, toe-down positive): what the sole can
        # transmit without rocking onto its heel / toe (ZMP inside the foot). None: no budget.
        self.ankle_budget_nm = ankle_budget_nm
        # The budget for another slope (the sole's slope changes with slope adaptation, 5.3).
        self._ankle_budget_for = ankle_budget_for
        self.limits = None if torque_limits_nm is None else np.asarray(torque_limits_nm, dtype=np.float64)
        self._limits_list: list[float] = [] if self.limits is None else self.limits.tolist()
        self.support = SupportTracker(stance, support)
        self.standing = standing or StandingController(StandingGains.for_robot(36.0, 0.6))
        self.mode = mode
        self._slope = slope_rad
        self.set_pattern(pattern)
        self.phase = touchdown_phase(pattern, stance) if phase is None else float(phase) % 1.0
        self.waiting = False  # phase held at the planned touch-down, swing foot not down yet
        self.set_gains(gains)
        self.pitch_rad = 0.0  # trunk pitch of the last tick, from the IMU
        self.landing_sole_rad: float | None = None  # slope under the stance foot, read flat (uphill +)
        self._since_touchdown_s = math.inf
        self.q_ref = np.zeros(6)
        self.qd_ref = np.zeros(6)

    # --- pattern, gains and mode ------------------------------------------------

    def set_gains(self, gains: WalkingGains) -> None:
        """New gains from the next tick (a parameter change while walking)."""
        self.gains = g = gains
        self._kp_sw = [g.swing_hip_kp_nm_rad, g.swing_knee_kp_nm_rad, g.swing_ankle_kp_nm_rad]
        self._kd_sw = [g.swing_hip_kd_nm_s_rad, g.swing_knee_kd_nm_s_rad, g.swing_ankle_kd_nm_s_rad]

    def set_pattern(self, pattern: TfsPattern, slope_rad: float | None = None) -> None:
        """Use a changed pattern from the next tick (phase unchanged, as TfsClock)."""
        if slope_rad is not None:
            if slope_rad != self._slope and self._ankle_budget_for is not None:
                self.ankle_budget_nm = self._ankle_budget_for(slope_rad)
            self._slope = slope_rad
        self.pattern = pattern
        self.table = PatternTable(pattern, self._slope)
        self._rate = pattern.omega_h_rad_s / (2.0 * math.pi)  # phase per second
        self._td_phase = (touchdown_phase(pattern, LEFT), touchdown_phase(pattern, RIGHT))

    @property
    def stance(self) -> int:
        return self.support.stance

    def stand(self) -> None:
        self.mode = "stand"

    def walk(self, stance: int = RIGHT, phase: float | None = None) -> None:
        """Start walking as if ``stance`` had just touched down (phase at its planned touch-down)."""
        self.mode = "walk"
        self.support.reset(stance)
        self.phase = self._td_phase[stance] if phase is None else float(phase) % 1.0
        self.waiting = False

    # --- phase ------------------------------------------------------------------

    def shift_stance_phase(self, shift_s: float) -> None:
        """Re-synchronise the phase to the stance leg's planned touch-down plus ``shift_s`` (thesis 5.2.1).

        The supervisor's stance phase shift after a pattern change (``Supervisor.phase_shift_s``:
        the time since the stance touch-down at which the new pattern continues). A phase held
        at the swing foot's landing is released. ValueError, phase unchanged, when ``shift_s`` is
        not finite or longer than one gait cycle either way.
        """
        period = self.pattern.cycle_period_s
        if not math.isfinite(shift_s) or abs(shift_s) > period:
            raise ValueError(f"phase shift {shift_s} s: must be finite and within one cycle period ({period:.3f} s)")
        self.phase = touchdown_phase(self.pattern, self.stance) + shift_s / period
        self.phase %= 1.0
        self.waiting = False

    def swing_progress(self) -> float:
        """Fraction of the swing leg's planned swing done: 0 at lift-off, 1 at its planned touch-down."""
        start = self._td_phase[self.stance]
        span = (self._td_phase[self.support.swing] - start) % 1.0 or 1.0
        return min(((self.phase - start) % 1.0) / span, 1.0)

    def _advance_phase(self, touched_down: bool, dt: float) -> None:
        if touched_down:
            # Re-synchronise: the new stance leg is at its planned touch-down.
            self.phase = self._td_phase[self.stance]
            self.waiting = False
            return
        target = self._td_phase[self.support.swing]  # the swing foot's planned landing
        before = (target - self.phase) % 1.0
        step = dt * self._rate
        if step >= before or self.waiting:
            # Hold just short of the landing phase until the switches see the foot down.
            self.phase = (target - 1e-6) % 1.0
            self.waiting = True
        else:
            self.phase = (self.phase + step) % 1.0

    # --- control law ------------------------------------------------------------

    def torques(
        self,
        joint_pos: ArrayLike,
        joint_vel: ArrayLike,
        imu_quat_xyzw: ArrayLike,
        imu_gyro: ArrayLike,
        contact_switches: ArrayLike,
        dt: float,
    ) -> NDArray[np.float64]:
        """One control tick: joint torques (N m) in JOINT_NAMES order."""
        q = np.asarray(joint_pos, dtype=np.float64)
        qd = np.asarray(joint_vel, dtype=np.float64)
        x, y, z, w = np.asarray(imu_quat_xyzw, dtype=np.float64).tolist()  # plain floats, one call
        pitch = self.pitch_rad = pitch_from_quaternion(x, y, z, w)  # kept: the gait-event detector reads it
        pitch_rate = float(np.asarray(imu_gyro)[1])
        if self.mode == "stand":
            return self.standing.torques(q, qd, pitch, pitch_rate)

        q_ref, qd_ref = self.follow_pattern(q, pitch, contact_switches, dt)
        self.q_ref, self.qd_ref = q_ref, qd_ref
        return self.reaction_torques(q, qd, pitch, pitch_rate, q_ref, qd_ref, self.stance)

    def follow_pattern(self, q_sagittal: NDArray[np.float64], pitch: float, contact_switches: ArrayLike,
                       dt: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """A walking tick's bookkeeping: the stance leg from the switches, the phase, the slope under
        a landed foot; the pattern's sagittal targets and rates at the new phase."""
        touched = self.support.update(contact_switches, dt, self.swing_progress() >= TOE_ONLY_FROM)
        self._advance_phase(touched, dt)
        self._read_landing_sole(touched, q_sagittal, pitch, contact_switches, dt)
        return self.table.sample(self.phase)

    def _read_landing_sole(self, touched: bool, q: NDArray[np.float64], pitch: float,
                           contact_switches: ArrayLike, dt: float) -> None:
        if touched:
            self.landing_sole_rad, self._since_touchdown_s = None, 0.0
            return
        self._since_touchdown_s += dt
        if self.landing_sole_rad is not None or self._since_touchdown_s > FLAT_FOOT_WINDOW_S:
            return
        switches = np.asarray(contact_switches, dtype=float)
        if np.all(switches[list(FOOT_SWITCHES[self.stance])] > 0.5):
            self.landing_sole_rad = -(pitch + float(np.sum(q[leg_slice(self.stance)])))

    def reaction_torques(
        self,
        q: NDArray[np.float64],
        qd: NDArray[np.float64],
        pitch: float,
        pitch_rate: float,
        q_ref: NDArray[np.float64],
        qd_ref: NDArray[np.float64],
        stance: int,
    ) -> NDArray[np.float64]:
        """Eqs 4.3-4.4 for a given stance leg (pure: no phase or support state)."""
        g = self.gains
        st, sw = leg_slice(stance).start, leg_slice(1 - stance).start
        # In plain floats, the same operations in the same order as on arrays would be (numpy's
        # per-call cost, not the arithmetic, is the time on 3-vectors).
        qa, qda, qra, qdra = q.tolist(), qd.tolist(), q_ref.tolist(), qd_ref.tolist()
        tau = [0.0] * 6
        # eq 4.4: swing leg joint PD to the pattern (unrolled: three joints, every tick).
        kp, kd = self._kp_sw, self._kd_sw
        h, k, a = sw, sw + 1, sw + 2
        t_h = kp[0] * (qra[h] - qa[h]) + kd[0] * (qdra[h] - qda[h])
        t_k = kp[1] * (qra[k] - qa[k]) + kd[1] * (qdra[k] - qda[k])
        t_a = kp[2] * (qra[a] - qa[a]) + kd[2] * (qdra[a] - qda[a])
        if self.limits is not None:
            # The reaction below must be the torque really applied: max(min(t, m), -m), spelt
            # out (the same comparisons, so the same value, NaN included).
            lim = self._limits_list
            m = lim[h]
            t_h = m if m < t_h else t_h
            t_h = -m if -m > t_h else t_h
            m = lim[k]
            t_k = m if m < t_k else t_k
            t_k = -m if -m > t_k else t_k
            m = lim[a]
            t_a = m if m < t_a else t_a
            t_a = -m if -m > t_a else t_a
        tau[h], tau[k], tau[a] = t_h, t_k, t_a
        # eq 4.3 line 1: trunk pitch (world) through the stance hip, minus the swing hip's reaction.
        tau[st + HIP] = (
            g.stance_pitch_kp_nm_rad * (pitch - self.pitch_setpoint_rad)
            + g.stance_pitch_kd_nm_s_rad * pitch_rate
            - t_h  # the swing hip's torque
        )
        # eq 4.3 line 2: the stance knee's reaction on the thigh drives the hip angle.
        tau[st + KNEE] = -(
            g.stance_knee_kp_nm_rad * (qra[st + HIP] - qa[st + HIP])
            + g.stance_knee_kd_nm_s_rad * (qdra[st + HIP] - qda[st + HIP])
        )
        # eq 4.3 line 3: the stance ankle's reaction on the shank drives the knee angle.
        ankle = -(
            g.stance_ankle_kp_nm_rad * (qra[st + KNEE] - qa[st + KNEE])
            + g.stance_ankle_kd_nm_s_rad * (qdra[st + KNEE] - qda[st + KNEE])
        )
        if self.ankle_budget_nm is not None:
            # A larger torque only rocks the foot about its heel or toe (the foot then rolls
            # and the stance leg loses its pivot): keep the ZMP inside the sole.
            lo, hi = self.ankle_budget_nm
            ankle = lo if lo > ankle else ankle  # min(max(ankle, lo), hi), spelt out
            ankle = hi if hi < ankle else ankle
        tau[st + ANKLE] = ankle
        return np.array(tau)

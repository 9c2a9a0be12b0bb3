"""3D walking controller: the reaction-torque law in the sagittal and frontal planes (thesis 6.1).

Joints in ``JOINT_NAMES_3D`` order: the six sagittal ones (hip pitch, knee, ankle pitch per
leg, as the planar controller), then per leg hip yaw, hip roll, ankle roll.

- Sagittal, eqs 6.2-6.3: the stance knee and ankle pitch and the swing leg's pitch joints are
  the planar controller's (eqs 4.3-4.4), pattern, phase and support state included.
- Trunk pitch and roll, eqs 6.1 and 6.4, solved together: the trunk feels minus the torque of
  every hip joint about that joint's axis, the axes rotated by the hip's yaw and roll
  (``R_p = R_hz R_hx R_hy`` for the pitch axis, ``R_r = R_hz R_hx`` for the roll axis, in the
  trunk frame). The stance hip pitch and roll torques are the two unknowns that make the
  trunk's roll and pitch torques equal the PD of each plane (the swing hips' reactions counted).
- Stance ankle roll, eq 6.5: its reaction on the leg drives the stance hip roll to the frontal
  reference (``FrontalPattern``, in the stance leg's sense: positive = trunk over the stance
  foot; joint angle = that times -1 for the left leg, +1 for the right, because a positive hip
  roll swings the foot to +y).
- Or, with a ``DampingPattern`` (strategy 2, thesis 7.1, ``core.lateral_damping``): the stance
  ankle roll is the damping force generator of eq 7.3, ``tau' = k_d (y_dot_hat - y_dot)`` with
  eq 7.2's reference velocity and the CoM's lateral velocity from the encoders and the IMU
  (beyond the thesis, plus ``k_p (y_hat - y)`` when the pattern's ``k_p`` is not 0: eq 7.1's
  position from the symmetric touch-down, ``DampingPattern.position_reference``).
  Everything else (6.1-6.4, 6.6, 6.7) is unchanged.
- Swing hip roll and ankle roll, eq 6.6: PD, the swing leg parallel to the stance leg (its
  hip roll follows the stance hip roll as sensed) and its sole level (ankle roll = minus the
  hip roll minus the trunk roll).
- Hip yaws, eq 6.7: PD to zero on both legs. Beyond the thesis, ``heading_gain`` > 0 (off by
  default): the swing hip yaw's target is ``-heading_gain`` times the heading error (IMU yaw
  against the yaw of the first walking tick), within ``HEADING_LIMIT_RAD``, so each footstep
  lands turned back toward the heading the walk began with and the stance hip's eq 6.7 turns the
  trunk onto it. Eq 6.7 alone lets the heading wander (hoap1_damping: +-30 deg over 300 s), and
  with it the lateral motion (README, 3D walking).

Signs: a positive joint torque turns the child by +axis and the parent by -axis; roll is about
+x (a positive trunk roll lowers its right side). Only sensed inputs: joint encoders, the IMU's
orientation and gyro, the contact switches.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tfs_controller.core.gains import check_gains, scales
from tfs_controller.core.imu import pitch_from_quaternion, roll_from_quaternion, yaw_from_quaternion
from tfs_controller.core.lateral_damping import CoMModel, ankle_roll_joint_torque, stance_sign
from tfs_controller.core.support import LEFT, RIGHT
from tfs_controller.core.walking import HIP, WalkingController, leg_slice
from tfs_pattern_gen.core.frontal import DampingPattern, FrontalPattern

N_SAGITTAL = 6
# Indices of the frontal joints within a 12-vector (JOINT_NAMES_3D order).
HIP_YAW, HIP_ROLL, ANKLE_ROLL = 0, 1, 2
HEADING_LIMIT_RAD = 0.1  # the most swing hip yaw a heading error asks for
HEADING_GAIN_MAX = 1.0  # swing hip yaw per heading error: 1 turns a step by the whole error


def frontal_index(leg: int, joint: int) -> int:
    """Index in JOINT_NAMES_3D of a leg's frontal joint (HIP_YAW, HIP_ROLL or ANKLE_ROLL)."""
    return N_SAGITTAL + 3 * leg + joint


@dataclass(frozen=True)
class FrontalGains:
    """Gains of eqs 6.4-6.7, SI units."""

    trunk_roll_kp_nm_rad: float
    trunk_roll_kd_nm_s_rad: float
    stance_ankle_roll_kp_nm_rad: float
    stance_ankle_roll_kd_nm_s_rad: float
    swing_hip_roll_kp_nm_rad: float
    swing_hip_roll_kd_nm_s_rad: float
    swing_ankle_roll_kp_nm_rad: float
    swing_ankle_roll_kd_nm_s_rad: float
    hip_yaw_kp_nm_rad: float
    hip_yaw_kd_nm_s_rad: float

    def __post_init__(self) -> None:
        check_gains(self)

    def to_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}


# The frontal rule, in the sagittal rule's form (core.gains): kp = c x torque scale,
# kd = d x kp x T. Chosen, then tried on hoap1 and nusbip3d (README, 3D walking): the thesis
# asks for stiffer frontal gains than the sagittal ones ("higher and more stiff", 6.2.1).
FRONTAL_COEFFICIENTS: dict[str, float] = {
    "c_roll": 10.0, "d_roll": 0.3,
    "c_st_ankle_roll": 2.0, "d_st_ankle_roll": 0.3,
    "c_sw_hip_roll": 6.0, "d_sw_hip_roll": 0.2,
    "c_sw_ankle_roll": 10.0, "d_sw_ankle_roll": 0.2,
    "c_hip_yaw": 3.0, "d_hip_yaw": 0.2,
}


def frontal_gains_for_robot(robot: Any, coefficients: dict[str, float] | None = None) -> FrontalGains:
    """The frontal rule applied to ``robot``; its file's ``gains:`` entries of these names win."""
    c = {**FRONTAL_COEFFICIENTS, **(coefficients or {})}
    s = scales(robot)
    t = s["time"]

    def pair(name: str, torque: float) -> tuple[float, float]:
        kp = c[f"c_{name}"] * torque
        return kp, c[f"d_{name}"] * kp * t

    values = (*pair("roll", s["stance"]), *pair("st_ankle_roll", s["stance"]),
              *pair("sw_hip_roll", s["swing_hip"]), *pair("sw_ankle_roll", s["swing_ankle"]),
              *pair("hip_yaw", s["swing_hip"]))
    derived = FrontalGains(*values).to_dict()
    names = set(derived)
    own = {k: float(v) for k, v in robot.gains.items() if k in names}
    return FrontalGains(**{**derived, **own})


def check_heading_gain(value: float) -> float:
    """``value`` when it is a heading gain the controller takes (0 .. HEADING_GAIN_MAX), else ValueError."""
    v = float(value)
    if not 0.0 <= v <= HEADING_GAIN_MAX:
        raise ValueError(f"heading_gain {value!r}: must be within 0 .. {HEADING_GAIN_MAX:g}")
    return v


def hip_axes(yaw: float, roll: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Pitch and roll axes of a hip in the trunk frame: ``R_hz R_hx y`` and ``R_hz x`` (eqs 6.1, 6.4)."""
    cy, sy, cr, sr = math.cos(yaw), math.sin(yaw), math.cos(roll), math.sin(roll)
    pitch_axis = np.array([-sy * cr, cy * cr, sr])
    roll_axis = np.array([cy, sy, 0.0])
    return pitch_axis, roll_axis


def stance_hip_torques(trunk_torque_xy: NDArray[np.float64], stance_axes: tuple[NDArray, NDArray],
                       swing_reaction_xy: NDArray[np.float64]) -> tuple[float, float]:
    """Stance hip (pitch, roll) torques whose reactions, with the swing hip's, give the trunk
    the torque ``trunk_torque_xy`` about its x (roll) and y (pitch) axes (eqs 6.1 and 6.4).

    The trunk feels ``-(tau_p a_p + tau_r a_r)`` from each hip; ``swing_reaction_xy`` is the
    swing hip's share, already with its sign.
    """
    a_p, a_r = stance_axes
    return _solve_2x2(float(a_p[0]), float(a_r[0]), float(a_p[1]), float(a_r[1]),
                      -(float(trunk_torque_xy[0]) - float(swing_reaction_xy[0])),
                      -(float(trunk_torque_xy[1]) - float(swing_reaction_xy[1])))


def _solve_2x2(a: float, b: float, c: float, d: float, e: float, f: float) -> tuple[float, float]:
    """``[[a, b], [c, d]] [x, y] = [e, f]`` by Cramer's rule (per tick: numpy's solve costs 20x more)."""
    det = a * d - b * c
    return (e * d - b * f) / det, (a * f - e * c) / det


def _axes_xy(yaw: float, roll: float) -> tuple[float, float, float, float]:
    """x, y components of the hip pitch and roll axes (hip_axes), as floats."""
    cy, sy, cr = math.cos(yaw), math.sin(yaw), math.cos(roll)
    return -sy * cr, cy * cr, cy, sy


class WalkingController3D(WalkingController):
    """Torques for the twelve joints (JOINT_NAMES_3D order): the planar controller's sagittal
    law with the 3D trunk coupling, plus the frontal and transverse joints (module docstring)."""

    def __init__(self, *args: Any, frontal: FrontalPattern, frontal_gains: FrontalGains,
                 ankle_roll_budget_nm: float | None = None, com_model: CoMModel | None = None,
                 heading_gain: float = 0.0, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.frontal_gains = frontal_gains
        self.heading_gain = check_heading_gain(heading_gain)
        self.heading_ref_rad: float | None = None  # the IMU yaw of the first walking tick
        # What the sole can transmit about its long edge before it rolls onto it (m g w / 2).
        self.ankle_roll_budget_nm = ankle_roll_budget_nm
        # The mass model strategy 2 estimates the CoM's lateral velocity with (core.lateral_damping).
        self.com_model = com_model
        self.damping: DampingPattern | None = None
        self.set_frontal(frontal)
        self.roll_rad = 0.0
        # Strategy 2's last tick (sensed, stance sense; 0 in eq 6.5's mode): CoM lateral position
        # from the stance ankle (m), its velocity and eq 7.2's reference (m/s), eq 7.3's torque (N m).
        self.lateral_y_m = 0.0
        self.lateral_y_dot_m_s = 0.0
        self.lateral_y_dot_ref_m_s = 0.0
        self.damping_torque_nm = 0.0
        self.q_ref = np.zeros(12)
        self.qd_ref = np.zeros(12)

    def set_frontal(self, frontal: FrontalPattern | DampingPattern) -> None:
        """A changed frontal reference from the next tick (a balance learner's action).

        A ``FrontalPattern`` replaces the hip-roll reference, and its ``damping`` (None: eq 6.5)
        the stance ankle's mode; a ``DampingPattern`` keeps the hip-roll reference and switches
        the stance ankle to strategy 2 with it (eqs 7.1-7.3), e.g. ``ctrl.set_frontal(
        ctrl.damping.with_phi(phi))`` at a touch-down.
        """
        if isinstance(frontal, DampingPattern):
            damping: DampingPattern | None = frontal
        elif isinstance(frontal, FrontalPattern):
            self.frontal = frontal
            damping = frontal.damping
        else:
            raise TypeError(f"set_frontal takes a FrontalPattern or a DampingPattern, got {type(frontal).__name__}")
        if damping is not None and self.com_model is None:
            raise ValueError("strategy 2 (a DampingPattern) needs the robot's CoMModel (com_model=)")
        self.damping = damping

    def step_time_s(self) -> float:
        """Time since the stance leg's planned touch-down, along the pattern's phase."""
        return ((self.phase - self._td_phase[self.stance]) % 1.0) * self.pattern.cycle_period_s

    def frontal_reference(self) -> tuple[float, float]:
        """Stance hip roll reference and rate in the stance leg's sense (eq 6.8 or 6.11)."""
        return self.frontal.sample_at(self.step_time_s(), 0.5 * self.pattern.cycle_period_s)

    def torques(
        self,
        joint_pos: ArrayLike,
        joint_vel: ArrayLike,
        imu_quat_xyzw: ArrayLike,
        imu_gyro: ArrayLike,
        contact_switches: ArrayLike,
        dt: float,
    ) -> NDArray[np.float64]:
        """One control tick: joint torques (N m) in JOINT_NAMES_3D order."""
        q = np.asarray(joint_pos, dtype=np.float64)
        qd = np.asarray(joint_vel, dtype=np.float64)
        x, y, z, w = np.asarray(imu_quat_xyzw, dtype=np.float64).tolist()  # plain floats, one call
        roll, pitch = roll_from_quaternion(x, y, z, w), pitch_from_quaternion(x, y, z, w)
        self.roll_rad, self.pitch_rad = roll, pitch
        gyro = np.asarray(imu_gyro, dtype=np.float64)
        roll_rate, pitch_rate = float(gyro[0]), float(gyro[1])
        if self.mode == "stand":
            return self._stand(q, qd, roll, pitch, roll_rate, pitch_rate)
        q_sag, qd_sag = self.follow_pattern(q[:N_SAGITTAL], pitch, contact_switches, dt)
        tau = np.zeros(12)
        stance, swing = self.stance, self.support.swing
        tau[:N_SAGITTAL] = self.reaction_torques(q[:N_SAGITTAL], qd[:N_SAGITTAL], pitch, pitch_rate,
                                                 q_sag, qd_sag, stance)
        q_ref = np.zeros(12)
        qd_ref = np.zeros(12)
        q_ref[:N_SAGITTAL], qd_ref[:N_SAGITTAL] = q_sag, qd_sag
        fg = self.frontal_gains
        qs, qds = q.tolist(), qd.tolist()
        st_hr, sw_hr = frontal_index(stance, HIP_ROLL), frontal_index(swing, HIP_ROLL)
        st_ar, sw_ar = frontal_index(stance, ANKLE_ROLL), frontal_index(swing, ANKLE_ROLL)
        # eq 6.5: the stance ankle roll's reaction on the leg drives the stance hip roll.
        ref, ref_rate = self.frontal_reference()
        sign = stance_sign(stance)
        ref, ref_rate = sign * ref, sign * ref_rate
        q_ref[st_hr], qd_ref[st_hr] = ref, ref_rate
        if self.damping is None:
            t_ar = -(fg.stance_ankle_roll_kp_nm_rad * (ref - qs[st_hr])
                     + fg.stance_ankle_roll_kd_nm_s_rad * (ref_rate - qds[st_hr]))
        else:
            t_ar = self._damping_torque(qs, qds, roll, (float(gyro[0]), float(gyro[1]), float(gyro[2])), stance)
        if self.ankle_roll_budget_nm is not None:
            t_ar = min(max(t_ar, -self.ankle_roll_budget_nm), self.ankle_roll_budget_nm)
        tau[st_ar] = t_ar
        q_ref[st_ar], qd_ref[st_ar] = -(qs[st_hr] + roll), -(qds[st_hr] + roll_rate)  # sole level (recorded)
        # eq 6.6: swing hip roll parallel to the stance leg, swing sole level.
        q_ref[sw_hr], qd_ref[sw_hr] = qs[st_hr], qds[st_hr]
        ar_ref, ar_rate = -(qs[sw_hr] + roll), -(qds[sw_hr] + roll_rate)
        q_ref[sw_ar], qd_ref[sw_ar] = ar_ref, ar_rate
        t_sw_hr = (fg.swing_hip_roll_kp_nm_rad * (qs[st_hr] - qs[sw_hr])
                   + fg.swing_hip_roll_kd_nm_s_rad * (qds[st_hr] - qds[sw_hr]))
        tau[sw_ar] = (fg.swing_ankle_roll_kp_nm_rad * (ar_ref - qs[sw_ar])
                      + fg.swing_ankle_roll_kd_nm_s_rad * (ar_rate - qds[sw_ar]))
        # eq 6.7: both hip yaws held at zero, the swing one's turned by a heading error (heading_gain).
        yaw = yaw_from_quaternion(x, y, z, w)
        if self.heading_ref_rad is None:
            self.heading_ref_rad = yaw
        error = math.remainder(yaw - self.heading_ref_rad, math.tau)
        sw_yaw_ref = min(max(-self.heading_gain * error, -HEADING_LIMIT_RAD), HEADING_LIMIT_RAD)
        q_ref[frontal_index(swing, HIP_YAW)] = sw_yaw_ref
        for leg in (LEFT, RIGHT):
            i = frontal_index(leg, HIP_YAW)
            ref_yaw = sw_yaw_ref if leg == swing else 0.0
            tau[i] = fg.hip_yaw_kp_nm_rad * (ref_yaw - qs[i]) - fg.hip_yaw_kd_nm_s_rad * qds[i]
        if self.limits is not None:
            lim = float(self.limits[sw_hr])
            t_sw_hr = min(max(t_sw_hr, -lim), lim)  # the reaction below must be the torque really applied
        tau[sw_hr] = t_sw_hr
        # eqs 6.1 and 6.4: the stance hip's pitch and roll torques hold the trunk upright in both planes.
        trunk_x = -(fg.trunk_roll_kp_nm_rad * roll + fg.trunk_roll_kd_nm_s_rad * roll_rate)
        trunk_y = -(self.gains.stance_pitch_kp_nm_rad * (pitch - self.pitch_setpoint_rad)
                    + self.gains.stance_pitch_kd_nm_s_rad * pitch_rate)
        sw_hp = leg_slice(swing).start + HIP
        px, py, rx, ry = _axes_xy(qs[frontal_index(swing, HIP_YAW)], qs[sw_hr])
        t_sw_hp = float(tau[sw_hp])
        swing_x, swing_y = -(t_sw_hp * px + t_sw_hr * rx), -(t_sw_hp * py + t_sw_hr * ry)
        px, py, rx, ry = _axes_xy(qs[frontal_index(stance, HIP_YAW)], qs[st_hr])
        tau_p, tau_r = _solve_2x2(px, rx, py, ry, -(trunk_x - swing_x), -(trunk_y - swing_y))
        tau[leg_slice(stance).start + HIP] = tau_p
        tau[st_hr] = tau_r
        self.q_ref, self.qd_ref = q_ref, qd_ref
        return tau

    def _damping_torque(self, qs: list[float], qds: list[float], roll: float,
                        gyro: tuple[float, float, float], stance: int) -> float:
        """Strategy 2 (thesis 7.1): eq 7.3's ``tau' = k_p (y_hat - y) + k_d (y_dot_hat - y_dot)``
        as a joint torque (the thesis's k_p = 0 unless the pattern names one, ``DampingPattern``)."""
        assert self.damping is not None and self.com_model is not None  # set_frontal checked
        y, y_dot = self.com_model.lateral(qs, qds, roll, gyro, stance)
        t = self.step_time_s()
        omega = self.pattern.omega_h_rad_s  # the stride frequency (eq 7.1): w t runs 0 .. pi over a step
        y_dot_ref = self.damping.velocity_at(t, omega)  # eq 7.2
        # eq 7.1 from the symmetric touch-down, the ankles the hip spacing apart (legs parallel, eq 6.6)
        y_ref = (self.damping.position_reference(t, omega, self.com_model.hip_spacing_m)
                 if self.damping.k_p_nm_m else 0.0)
        tau_prime = self.damping.torque(y_dot_ref, y_dot, y_ref, y)  # eq 7.3
        self.lateral_y_m, self.lateral_y_dot_m_s = y, y_dot
        self.lateral_y_dot_ref_m_s, self.damping_torque_nm = y_dot_ref, tau_prime
        return ankle_roll_joint_torque(tau_prime, stance)

    def _stand(self, q: NDArray[np.float64], qd: NDArray[np.float64], roll: float, pitch: float,
               roll_rate: float, pitch_rate: float) -> NDArray[np.float64]:
        tau = np.zeros(12)
        tau[:N_SAGITTAL] = self.standing.torques(q[:N_SAGITTAL], qd[:N_SAGITTAL], pitch, pitch_rate)
        kp, kd = self.standing.gains.kp_nm_rad[0], self.standing.gains.kd_nm_s_rad[0]
        tau[N_SAGITTAL:] = -kp * q[N_SAGITTAL:] - kd * qd[N_SAGITTAL:]
        roll_term = self.standing.gains.kp_pitch_nm_rad * roll + self.standing.gains.kd_pitch_nm_s_rad * roll_rate
        for leg in (LEFT, RIGHT):
            tau[frontal_index(leg, HIP_ROLL)] += 0.5 * roll_term
        return tau


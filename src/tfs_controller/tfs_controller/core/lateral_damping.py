"""Strategy 2's frontal balance (thesis 7.1): the stance ankle roll as a damping force generator.

The stance ankle roll torque is ``tau' = k_d (y_dot_hat - y_dot)`` (eq 7.3, the spring k_p = 0;
beyond the thesis a pattern may name a ``k_p``: ``+ k_p (y_hat - y)``, ``DampingPattern``),
with ``y_dot_hat = R_y w cos(w t) + phi`` (eq 7.2, the rate of eq 7.1's ``R_y sin(w t) + phi t``),
``w`` the stride frequency (``omega_h``, so ``w t`` runs 0 .. pi over a step: the lateral speed is
largest at the touch-downs and zero at mid-step, figs 7.5-7.6), ``t`` the time since the step's
touch-down (``WalkingController3D.step_time_s``). The reference is
``tfs_pattern_gen.core.frontal.DampingPattern``.

Units (our reading; the thesis states none and its table 7.1 is garbled): ``y`` is the lateral
position of the whole-body CoM, in metres, in the stance leg's sense (positive toward the stance
foot, i.e. outward over it). So ``R_y`` is the lateral excursion planned over a step (m: HOAP-I's
CoM travels about half its 0.078 m hip spacing, which the thesis's R_y = 0.4 could only be in
decimetres), ``phi`` a lateral velocity (m/s) added over the whole step (positive: toward the
stance foot; it shifts where the CoM is at the next touch-down by ``phi T``), ``k_d`` N m of
ankle torque per m/s of velocity error (N m s/m). README, "Where we depart from the thesis".

``y_dot`` comes from sensed signals only (``CoMModel.lateral``): the joint encoders give the
whole-body CoM relative to the stance ankle in the trunk frame (each link's CoM by the legs'
forward kinematics, both legs, masses and lengths from the robot file); the IMU's roll turns it
into the heading frame (yaw does not change a lateral component taken in the trunk's heading
frame; pitch does not either); its rate is the joints' contribution (a directional derivative of
the kinematics along the joint rates) plus the gyro's ``w x r``. The stance ankle is taken for
still (the pivot): when the foot rocks on its edge the estimate is the CoM's velocity relative to
the moving ankle. Ground truth is used only to test it (test_lateral_damping).

The joint torque is the reaction of ``tau'``: a positive ankle-roll joint torque turns the foot
by +x and the leg by -x, and a torque of -x on the leg moves the CoM toward +y. So for the right
stance (foot at -y) the joint torque is ``-tau'``, for the left ``+tau'``:
``-stance_sign(stance) tau'``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from tfs_controller.core.support import LEFT, RIGHT

# Per-leg joint indices in JOINT_NAMES_3D order: sagittal (hip pitch, knee, ankle pitch) at
# 3 leg + 0..2, frontal (hip yaw, hip roll, ankle roll) at 6 + 3 leg + 0..2.
N_SAGITTAL = 6
EPS_S = 1e-4  # the directional derivative's step along the joint rates (s)

Vec = tuple[float, float, float]


def _ry(a: float, v: Vec) -> Vec:
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2])


def _rx(a: float, v: Vec) -> Vec:
    c, s = math.cos(a), math.sin(a)
    return (v[0], c * v[1] - s * v[2], s * v[1] + c * v[2])


def _rz(a: float, v: Vec) -> Vec:
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def stance_sign(leg: int) -> float:
    """Joint hip roll per unit of stance-sense roll (trunk over the stance foot; core.walking3d)."""
    return -1.0 if leg == LEFT else 1.0


@dataclass(frozen=True)
class CoMModel:
    """The robot's mass distribution, as the MJCF builds it (core.mjcf), for the CoM estimate:
    trunk frame at the hip centre, hips at +-``hip_spacing_m / 2`` (left +y), per leg hip yaw (z),
    roll (x), pitch (y) at the hip, knee (y) ``thigh_m`` below, ankle pitch (y) and roll (x)
    ``shank_m`` below that; link CoMs on the link axes, the foot's ahead and below the ankle."""

    hip_spacing_m: float
    thigh_m: float
    shank_m: float
    trunk_kg: float
    thigh_kg: float
    shank_kg: float
    foot_kg: float
    trunk_com_m: float  # above the hip centre
    thigh_com_m: float  # below the hip
    shank_com_m: float  # below the knee
    foot_com_x_m: float  # ahead of the ankle
    foot_com_z_m: float  # above the ankle (negative: below)

    @classmethod
    def for_robot(cls, robot: Any) -> CoMModel:
        """From a RobotSpec (mujoco_bridge.core.robot): the numbers its MJCF is built from."""
        f = robot.foot
        return cls(robot.hip_spacing_m, robot.thigh.length_m, robot.shank.length_m, robot.trunk.mass_kg,
                   robot.thigh.mass_kg, robot.shank.mass_kg, f.mass_kg, robot.trunk.com_offset_m,
                   robot.thigh.com_offset_m, robot.shank.com_offset_m, f.com_offset_x_m,
                   f.com_height_m - f.height_m)

    @property
    def mass_kg(self) -> float:
        return self.trunk_kg + 2.0 * (self.thigh_kg + self.shank_kg + self.foot_kg)

    def _leg(self, leg: int, q: list[float]) -> tuple[Vec, Vec]:
        """(sum of m p over the leg's links, ankle position), trunk frame."""
        h, k, a = q[3 * leg: 3 * leg + 3]
        yaw, roll, ar = q[N_SAGITTAL + 3 * leg: N_SAGITTAL + 3 * leg + 3]
        y0 = 0.5 * self.hip_spacing_m * (1.0 if leg == LEFT else -1.0)

        def out(pitch: float, v: Vec) -> Vec:  # R_z(yaw) R_x(roll) R_y(pitch) v: consecutive pitches add
            return _rz(yaw, _rx(roll, _ry(pitch, v)))

        thigh = out(h, (0.0, 0.0, -1.0))
        shank = out(h + k, (0.0, 0.0, -1.0))
        foot = _rz(yaw, _rx(roll, _ry(h + k + a, _rx(ar, (self.foot_com_x_m, 0.0, self.foot_com_z_m)))))
        knee = (self.thigh_m * thigh[0], y0 + self.thigh_m * thigh[1], self.thigh_m * thigh[2])
        ankle = (knee[0] + self.shank_m * shank[0], knee[1] + self.shank_m * shank[1],
                 knee[2] + self.shank_m * shank[2])
        mt, ms, mf = self.thigh_kg, self.shank_kg, self.foot_kg
        ct, cs = self.thigh_com_m, self.shank_com_m
        mp = tuple(mt * ((0.0, y0, 0.0)[i] + ct * thigh[i]) + ms * (knee[i] + cs * shank[i])
                   + mf * (ankle[i] + foot[i]) for i in range(3))
        return (mp[0], mp[1], mp[2]), ankle

    def com_from_ankle(self, q: list[float], stance: int) -> Vec:
        """Whole-body CoM minus the stance ankle, trunk frame (m)."""
        (lx, ly, lz), left_ankle = self._leg(LEFT, q)
        (rx, ry, rz), right_ankle = self._leg(RIGHT, q)
        m = self.mass_kg
        ax, ay, az = right_ankle if stance == RIGHT else left_ankle
        return ((lx + rx) / m - ax, (ly + ry) / m - ay, (lz + rz + self.trunk_kg * self.trunk_com_m) / m - az)

    def lateral_position(self, q: list[float], roll_rad: float, stance: int) -> tuple[float, float]:
        """The CoM's lateral position relative to the stance ankle (stance sense, heading frame, m)
        and its height above it in the trunk frame (m)."""
        u = self.com_from_ankle(q, stance)
        return -stance_sign(stance) * (math.cos(roll_rad) * u[1] - math.sin(roll_rad) * u[2]), u[2]

    def lateral(self, q: list[float], qd: list[float], roll_rad: float, gyro_rad_s: Vec,
                stance: int) -> tuple[float, float]:
        """The CoM's lateral position (m) and velocity (m/s) relative to the stance ankle, in the
        stance leg's sense (positive toward the stance foot), heading frame (module docstring)."""
        u = self.com_from_ankle(q, stance)
        ahead = self.com_from_ankle([qi + EPS_S * vi for qi, vi in zip(q, qd, strict=True)], stance)
        wx, wy, wz = gyro_rad_s
        # trunk-frame velocity of the CoM relative to the ankle: w x u + du/dt
        vy = wz * u[0] - wx * u[2] + (ahead[1] - u[1]) / EPS_S
        vz = wx * u[1] - wy * u[0] + (ahead[2] - u[2]) / EPS_S
        c, s = math.cos(roll_rad), math.sin(roll_rad)
        side = -stance_sign(stance)
        return side * (c * u[1] - s * u[2]), side * (c * vy - s * vz)


    def rolling_state(self, q: list[float], qd: list[float], roll_rad: float, gyro_rad_s: Vec,
                      stance: int) -> tuple[float, float]:
        """The "robot rolling position and velocity" of 6.3.1 at a touch-down of ``stance``, sensed:
        the roll angle of fig. 6.5's one-link model, the line from the new stance ankle to the
        whole-body CoM (``y / h``, stance sense), and its rate (rad, rad/s).

        The rate is taken through the leg that has carried the robot until now, whose foot is
        still planted at the touch-down tick: through the landing leg it would read the impact
        (its hip roll rate jumps within the first millisecond), and the CoM's velocity is the same
        whichever ankle it is measured from, both being still."""
        y_new, h = self.lateral_position(q, roll_rad, stance)
        _, v_old = self.lateral(q, qd, roll_rad, gyro_rad_s, 1 - stance)
        return y_new / h, -v_old / h  # the old stance sense points the other way


def ankle_roll_joint_torque(tau_prime_nm: float, stance: int) -> float:
    """The stance ankle roll joint torque whose reaction on the leg is eq 7.3's ``tau'`` (module docstring)."""
    return -stance_sign(stance) * tau_prime_nm


__all__ = ["CoMModel", "ankle_roll_joint_torque"]

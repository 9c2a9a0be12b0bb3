"""The external force on the robot, from what it senses (thesis 5.1.1 state f_t; 5.2: "the sensed
or the computed external force").

A momentum observer (the disturbance observer of De Luca's collision detection, here on the
whole body's horizontal momentum): with P the robot's forward momentum and F the ground's
forward reaction on both feet,

    dP/dt = F + f_t,   r(t) = K (P(t) - P(0) - integral_0^t (F + r) dt)

makes r follow f_t through a first-order lag of time constant 1/K, with no differentiation of
measured velocities.

- P = M dx_G/dt, x_G the centre of mass relative to the stance sole's pivot, from the joint
  encoders, their rates and the IMU pitch and gyro (planar kinematics of the robot file's links):
  the pivot is the toe when the sensed foot pitch says the heel is off, the heel when the toe
  is, else the sole below the ankle (flat ground).
- F from the ankle force/torque sensors: the ground's force on a foot is minus the sensor's force
  (the shank's force on the foot) minus the foot's weight, rotated to the world by the foot's
  pitch; a foot with every contact switch open carries none. The feet's own accelerations are
  neglected (1 kg feet: a few newtons at touch-down).

Pure numpy; no ground truth enters (``/ground_truth/push`` is only compared against).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mujoco_bridge.core.robot import FEET, RobotSpec

G = 9.81
OBSERVER_GAIN_1_S = 20.0  # K
FINITE_DIFFERENCE_S = 1e-4  # for dx_G/dt along the sensed joint and pitch rates
ROLL_RAD = 0.01  # stance foot pitch beyond which it rolls on its toe or heel (flat ground)
LANDING_HOLD_S = 0.03  # the estimate holds this long after a foot lands (impact)


class PlanarBody:
    """Link CoM positions of the planar biped relative to the hip (world axes, x forward, z up)."""

    def __init__(self, robot: RobotSpec) -> None:
        self.robot = robot
        t, th, sh, ft = robot.trunk, robot.thigh, robot.shank, robot.foot
        self.mass_kg = robot.total_mass_kg()
        self._foot_com = np.array([ft.com_offset_x_m, ft.com_height_m - ft.height_m])
        self._m = (t.mass_kg, th.mass_kg, sh.mass_kg, ft.mass_kg)
        self._c = (t.com_offset_m, th.com_offset_m, sh.com_offset_m)
        self._l = (th.length_m, sh.length_m)

    def foot_pitch(self, q: NDArray[np.float64], pitch: float, leg: int) -> float:
        """World pitch of a foot (MuJoCo +y sense: toe down positive)."""
        return float(pitch + q[3 * leg] + q[3 * leg + 1] + q[3 * leg + 2])

    def ankle(self, q: NDArray[np.float64], pitch: float, leg: int) -> NDArray[np.float64]:
        h = pitch + q[3 * leg]
        hk = h + q[3 * leg + 1]
        return -np.array([self._l[0] * math.sin(h) + self._l[1] * math.sin(hk),
                          self._l[0] * math.cos(h) + self._l[1] * math.cos(hk)])

    def com(self, q: NDArray[np.float64], pitch: float) -> NDArray[np.float64]:
        """Whole-body centre of mass relative to the hip."""
        mt, mth, msh, mf = self._m
        ct, cth, csh = self._c
        total = mt * ct * np.array([math.sin(pitch), math.cos(pitch)])
        for leg in range(len(FEET)):
            h = pitch + q[3 * leg]
            hk = h + q[3 * leg + 1]
            down_h, down_hk = np.array([math.sin(h), math.cos(h)]), np.array([math.sin(hk), math.cos(hk)])
            knee = -self._l[0] * down_h
            ankle = knee - self._l[1] * down_hk
            theta = hk + q[3 * leg + 2]
            c, s = math.cos(theta), math.sin(theta)
            fx, fz = self._foot_com
            foot = ankle + np.array([fx * c + fz * s, -fx * s + fz * c])
            total = total - mth * cth * down_h + msh * (knee - csh * down_hk) + mf * foot
        return total / self.mass_kg

    def pivot_x(self, q: NDArray[np.float64], pitch: float, leg: int) -> float:
        """Where ``leg``'s sole is at rest on the ground, along the sole from below the ankle: the
        toe when the foot has pitched toe-down beyond ``ROLL_RAD`` (heel off), the heel when
        toe-up beyond it, else below the ankle (flat: every point of the sole is at rest)."""
        theta = self.foot_pitch(q, pitch, leg)
        ft = self.robot.foot
        return ft.toe_length_m if theta > ROLL_RAD else -ft.heel_length_m if theta < -ROLL_RAD else 0.0

    def com_from_pivot(self, q: NDArray[np.float64], pitch: float, stance: int,
                       pivot_x: float) -> NDArray[np.float64]:
        """Centre of mass relative to the sole point ``pivot_x`` of the stance foot."""
        theta = self.foot_pitch(q, pitch, stance)
        z = -self.robot.foot.height_m
        c, s = math.cos(theta), math.sin(theta)
        pivot = self.ankle(q, pitch, stance) + np.array([pivot_x * c + z * s, -pivot_x * s + z * c])
        return self.com(q, pitch) - pivot


class PushForceObserver:
    """``update`` once per control tick; ``force_n`` is the estimate of f_t (N, forward +)."""

    def __init__(self, robot: RobotSpec, gain_1_s: float = OBSERVER_GAIN_1_S) -> None:
        self.body = PlanarBody(robot)
        self.gain = gain_1_s
        self.force_n = 0.0
        self._p0: float | None = None
        self._integral = 0.0
        self._loaded = np.zeros(len(FEET), dtype=bool)
        self._hold_s = 0.0

    def momentum(self, q: NDArray[np.float64], qd: NDArray[np.float64], pitch: float, pitch_rate: float,
                 stance: int) -> float:
        """Forward momentum M dx_G/dt (kg m/s), the stance foot at rest."""
        h = FINITE_DIFFERENCE_S
        px = self.body.pivot_x(q, pitch, stance)  # one pivot for both ends of the difference
        x0 = self.body.com_from_pivot(q, pitch, stance, px)[0]
        x1 = self.body.com_from_pivot(q + h * qd, pitch + h * pitch_rate, stance, px)[0]
        return self.body.mass_kg * (x1 - x0) / h

    def ground_force(self, q: NDArray[np.float64], pitch: float, ankle_force_n: NDArray[np.float64],
                     foot_loaded: ArrayLike) -> float:
        """Forward ground reaction on both feet (N) from the ankle sensors."""
        loaded = np.asarray(foot_loaded, dtype=bool)
        total = 0.0
        for leg in range(len(FEET)):
            if not loaded[leg]:
                continue
            theta = self.body.foot_pitch(q, pitch, leg)
            fx, fz = float(ankle_force_n[leg, 0]), float(ankle_force_n[leg, 2])
            total -= fx * math.cos(theta) + fz * math.sin(theta)  # world x of minus the sensor's force
        return total

    def update(self, joint_pos: ArrayLike, joint_vel: ArrayLike, pitch: float, pitch_rate: float,
               ankle_force_n: ArrayLike, foot_loaded: ArrayLike, stance: int, dt: float) -> float:
        q = np.asarray(joint_pos, dtype=np.float64)
        qd = np.asarray(joint_vel, dtype=np.float64)
        ft = np.asarray(ankle_force_n, dtype=np.float64)
        loaded = np.asarray(foot_loaded, dtype=bool)
        landed = loaded & ~self._loaded
        self._loaded = loaded
        if np.any(landed):
            self._hold_s = LANDING_HOLD_S
        self._hold_s = max(self._hold_s - dt, 0.0)
        if not np.any(loaded) or self._hold_s > 0.0:
            # Airborne (hard pushes make the robot hop): no foot is at rest, so P is unknown;
            # and for LANDING_HOLD_S after a foot lands, its deceleration (the neglected foot
            # inertia) dominates the ground force. The estimate holds; the observer is re-based.
            self._p0 = None
            return self.force_n
        # The anchor is the foot that carries more of the weight (the sensors' -F_z), not the
        # controller's stance leg: that one can still be named while its foot lifts off.
        anchor = int(np.argmin(ft[:, 2]))
        p = self.momentum(q, qd, pitch, pitch_rate, anchor)
        f = self.ground_force(q, pitch, ft, loaded)
        if self._p0 is None:  # start, or landing: continue from the held estimate
            self._p0 = p - self._integral - self.force_n / self.gain
        # No re-basing when the stance foot changes: the error the rolling old stance foot built
        # into P (its ankle is not at rest at heel-off) vanishes with the new anchor, and the
        # observer's response to that jump cancels the error's earlier response.
        self._integral += (f + self.force_n) * dt
        self.force_n = self.gain * (p - self._p0 - self._integral)
        return self.force_n

"""Planned lateral (frontal-plane) motion of one step, from the hip-roll reference (thesis 6.1-6.2).

The sagittal plan (`planned_motion.plan_step`: trunk upright, stance foot flat, chain
rooted at the stance ankle) gains a lateral coordinate from the hip-roll reference
theta(s) of eq 6.8 (or 6.11), under the thesis's own frontal joint scheme:

* the trunk is upright in roll too (eq 6.4 holds the body roll at zero), so the pelvis
  is level and the two hip axes sit ``hip_spacing_m`` apart at one height;
* the swing leg is kept parallel with the stance leg (eq 6.6: "the swing leg motion is
  maintained to be parallel with the stance leg motion"), so both legs lean by theta;
* the stance sole stays flat (its ankle roll takes up -theta), the swing sole is kept
  parallel to the ground (the swing ankle roll of eq 6.6), so neither foot rolls.

Each leg is the sagittal leg rotated about the roll (x) axis by theta (hip roll before
pitch: ``R_r = R_hz R_hx``, eq 6.1), which for the stance leg is a rotation of the whole
sagittal chain about the stance ankle's roll axis. Frame of the step (the left-support
step plan_step evaluates; the right-support step is its mirror image): origin at the stance
ankle, x forward, z up, y lateral pointing from the midline toward the stance foot, so the
midline between the feet is ``y = -w / 2`` and positive theta moves the trunk over the
stance foot (core/frontal.py's sense). A link point of sagittal height z' above the stance
ankle (on the leg chains; the trunk CoM and the swing foot CoM ride on the hip centre and the
swing ankle, un-rolled) is at

    y = z' sin(theta) + b,   z = z' cos(theta),      b = 0 (stance leg), -w / 2 (hip centre), -w (swing leg)

and its accelerations follow by differentiating (``_rolled``). Forward positions x are the
sagittal plan's. Two readings, our own:

* The sagittal terms (f1-f3, s1-s5) stay those of the sagittal plan: the thesis treats the
  three planes as "weakly coupled" (chapter 6 introduction) and keeps the sagittal
  objectives "exactly the same as for ... the previous 2D" walking (6.2). The roll lowers
  the hip by z' (1 - cos theta), 2.6 % at x_HOAP's 0.23 rad; only the frontal terms see it.
* Rate of angular momentum about the roll axis (eq 4.2's x component): the legs' links
  ``-I_roll theta''`` (both legs roll by theta, a rotation of -theta about +x); trunk and
  feet do not roll. The product terms of eq 4.2 and the links' pitch (which mixes some yaw
  inertia into the world roll axis) are left out: for every robot here they are below 1 %
  of the ``m z y''`` terms.

Stance-ankle roll torque (eq 3.15's frontal twin: the roll (x) component of the moment the
stance ankle must supply to the links it carries, all but the stance foot)::

    tau_ar = sum_i ( m_i y_i (g + z_i'') - m_i z_i y_i'' + dH_Gi,x )

and the frontal ZMP (eq 4.1's y twin, moments about the ground point under the ankle, all
links)::

    y_zmp = sum_i ( m_i y_i (g + z_i'') - m_i (z_i + h_a) y_i'' + dH_Gi,x ) / sum_i m_i (g + z_i'')

Flat ground is assumed for the roll (the x axis is horizontal); the 3D robots walk on flat
ground (thesis chapters 6-7).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tfs_pattern_gen.core.planned_motion import G, PlannedStep, RobotLike, _Foot

Array = NDArray[np.float64]
Roll = tuple[Array, Array, Array]  # theta, theta', theta'' (P, N)


class _AxisInertia(Protocol):
    @property
    def roll_kg_m2(self) -> float: ...


class _Frontal(Protocol):
    @property
    def inertia(self) -> dict[str, _AxisInertia]: ...


class _Foot3d(_Foot, Protocol):
    @property
    def width_m(self) -> float: ...


class Robot3dLike(RobotLike, Protocol):
    """What the frontal plan reads of ``mujoco_bridge.core.robot.RobotSpec`` beyond `RobotLike`."""

    @property
    def foot(self) -> _Foot3d: ...
    @property
    def hip_spacing_m(self) -> float: ...
    @property
    def frontal(self) -> _Frontal | None: ...


def roll_reference(
    d: ArrayLike,
    s: ArrayLike,
    step_period_s: float,
    r: float = 1.0,
    c: float = 0.0,
    halves: tuple[float, float, float] | None = None,
) -> Roll:
    """Hip-roll reference theta(s) and its first two rates, (P, N), for amplitudes d (P, k) or (k,).

    Eq 6.8: ``R sum_i D_i sin(i w s) + c``, ``w = pi / T``; with ``halves = (c1, R1, c2)`` eq 6.11
    (``c1 + R1 D1 sin(w s)`` to T/2, then ``c2 + R2 D1 sin(w s)``, R2 from continuity at T/2), as
    `core.frontal.FrontalPattern.sample` (which this matches on [0, T], vectorised over a
    population and with the second rate added). s is the time since the touch-down; past T (the
    plan's window beyond the planned touch-down) the series simply continues.
    """
    d = np.atleast_2d(np.asarray(d, dtype=float))
    s = np.asarray(s, dtype=float)
    w = np.pi / step_period_s
    if halves is None:
        i = np.arange(1, d.shape[1] + 1, dtype=float)
        arg = np.multiply.outer(s, i * w)  # (N, k)
        amp = r * d  # (P, k)
        q = np.sin(arg) @ amp.T + c  # eq 6.8, (N, P)
        qd = (np.cos(arg) * (i * w)) @ amp.T
        qdd = -(np.sin(arg) * (i * w) ** 2) @ amp.T
        return q.T, qd.T, qdd.T
    c1, r1, c2 = halves
    d1 = d[:, :1]  # (P, 1)
    if np.any(d1 == 0.0):
        raise ValueError("eq 6.11 needs a non-zero D1")
    r2 = (c1 + r1 * d1 - c2) / d1  # continuity at T/2 (eq 6.11)
    first = (s <= 0.5 * step_period_s)[None, :]
    amp = np.where(first, r1 * d1, r2 * d1)  # (P, N)
    sn, cs = np.sin(w * s)[None, :], np.cos(w * s)[None, :]
    q = np.where(first, c1, c2) + amp * sn  # eq 6.11
    return q, amp * w * cs, -amp * w**2 * sn


@dataclass(frozen=True)
class PlannedFrontal:
    """The lateral part of one planned step, arrays (P, N) unless noted; frame: module docstring."""

    roll: Array  # theta, the hip-roll reference (stance leg's sense), rad
    roll_rate: Array
    com_y: Array  # (P, 7, N) link CoMs' lateral positions (links in plan_step's order), m
    com_z: Array  # (P, 7, N) their heights above the stance ankle with the legs rolled, m
    cg_y: Array  # lateral CG position, m (the midline is at -hip_spacing_m / 2)
    cg_vel_y: Array  # its rate, m/s
    ankle_roll_torque: Array  # tau_ar, N m: the stance ankle roll's torque on the leg (module docstring)
    zmp_y: Array  # frontal ZMP, m from the stance ankle (the stance sole spans +-sole_half_width_m)
    swing_ankle_y: Array  # the swing ankle's lateral position, m (-hip_spacing_m when theta = 0)
    sole_half_width_m: float
    hip_spacing_m: float


def _rolled(zp: Array, zpd: Array, zpdd: Array, roll: Roll) -> tuple[Array, Array, Array, Array, Array]:
    """y, y', y'' and z, z'' of points at sagittal height zp (with rates) rolled by theta (module docstring)."""
    q, qd, qdd = (v[:, None, :] for v in roll)
    sn, cs = np.sin(q), np.cos(q)
    y = zp * sn
    yd = zpd * sn + zp * cs * qd
    ydd = zpdd * sn + 2.0 * zpd * cs * qd + zp * (cs * qdd - sn * qd**2)
    z = zp * cs
    zdd = zpdd * cs - 2.0 * zpd * sn * qd - zp * (sn * qdd + cs * qd**2)
    return y, yd, ydd, z, zdd


def plan_frontal(plan: PlannedStep, roll: Roll, robot: Robot3dLike, slope_rad: float = 0.0) -> PlannedFrontal:
    """The lateral motion, stance-ankle roll torque and frontal ZMP of ``plan`` (made with ``slope_rad``)
    under ``roll``."""
    if plan.com_vel is None:
        raise ValueError("the planned step carries no link velocities (plan_step makes them)")
    if robot.frontal is None:
        raise ValueError("the frontal plan needs a 3D robot (model: 3d, with frontal inertias)")
    w = robot.hip_spacing_m
    f = robot.foot
    # Pivot height k of each carried link's CoM above its rolled point (z' = z - k) and the lateral
    # offset b of its chain: trunk on the hip centre, legs rolled whole, swing foot on the swing ankle.
    foot_com_z = f.com_offset_x_m * np.sin(slope_rad) + (f.com_height_m - f.height_m) * np.cos(slope_rad)  # plan_step's
    k = np.array([robot.trunk.com_offset_m, 0.0, 0.0, 0.0, 0.0, foot_com_z])[None, :, None]
    b = np.array([-0.5 * w, 0.0, 0.0, -w, -w, -w])[None, :, None]
    zp = plan.com_pos[:, :6, 1] - k
    y, yd, ydd, z, zdd = _rolled(zp, plan.com_vel[:, :6, 1], plan.com_acc[:, :6, 1], roll)
    y, z = y + b, z + k
    # The stance foot (link 6) does not move.
    n_rows, n_s = plan.com_pos.shape[0], plan.s.size
    zero = np.zeros((n_rows, 1, n_s))
    y7 = np.concatenate([y, zero], axis=1)
    yd7 = np.concatenate([yd, zero], axis=1)
    ydd7 = np.concatenate([ydd, zero], axis=1)
    z7 = np.concatenate([z, plan.com_pos[:, 6:, 1]], axis=1)
    zdd7 = np.concatenate([zdd, zero], axis=1)

    masses = np.array([robot.trunk.mass_kg, robot.thigh.mass_kg, robot.shank.mass_kg,
                       robot.thigh.mass_kg, robot.shank.mass_kg, f.mass_kg, f.mass_kg])
    m = masses[None, :, None]
    inertia = robot.frontal.inertia
    i_roll = np.array([0.0, inertia["thigh"].roll_kg_m2, inertia["shank"].roll_kg_m2,
                       inertia["thigh"].roll_kg_m2, inertia["shank"].roll_kg_m2, 0.0, 0.0])
    hdot_x = -i_roll[None, :, None] * roll[2][:, None, :]  # eq 4.2, x: a rotation of -theta about +x

    # eq 3.15's roll twin about the stance ankle, over the links it carries (all but the stance foot).
    terms = m * (y7 * (G + zdd7) - z7 * ydd7) + hdot_x
    ankle_roll_torque = terms[:, :6].sum(axis=1)
    # eq 4.1's y twin, about the ground point under the stance ankle, every link.
    h_a = f.height_m
    num = (m * (y7 * (G + zdd7) - (z7 + h_a) * ydd7) + hdot_x).sum(axis=1)
    den = (m * (G + zdd7)).sum(axis=1)
    mtot = masses.sum()
    swing_ankle_y = _rolled(plan.com_pos[:, 5:6, 1] - foot_com_z, plan.com_vel[:, 5:6, 1],
                            plan.com_acc[:, 5:6, 1], roll)[0][:, 0] - w
    return PlannedFrontal(
        roll=roll[0], roll_rate=roll[1], com_y=y7, com_z=z7,
        cg_y=(m * y7).sum(axis=1) / mtot, cg_vel_y=(m * yd7).sum(axis=1) / mtot,
        ankle_roll_torque=ankle_roll_torque, zmp_y=num / den, swing_ankle_y=swing_ankle_y,
        sole_half_width_m=0.5 * f.width_m, hip_spacing_m=w,
    )

"""Planned motion of one step: rigid-body kinematics and the ZMP / ankle torque it implies.

The planned motion is the pattern played on the robot with the stance foot
flat on the terrain and the trunk upright (the stance-leg controller holds the
trunk pitch at zero in the world, thesis eq 4.3), so every link's world
pitch is known from the joint pattern alone and the chain is rooted at the
stance ankle. World frame: x forward (horizontal), z up, origin at the stance
ankle; gravity -z. Pitch angles are positive toe-down (about +y), so a point
mass has angular momentum ``m (z xdot - x zdot)`` about y (eq 3.15 terms).

The step evaluated is the left-support step of the cycle, cycle time
``t = t2 - Ts + s`` for step time ``s`` in ``[0, Ts]`` (left support is
``[t5 - T, t2)``); the window runs on to ``(1 + extend) Ts`` with the same
leg roles so a late touch-down can still be found. The left leg uses R_I, the
right R_II throughout (the roles do not change inside the window). By the
symmetry of eqs 3.5-3.7 the right-support step is the same motion.

Vectorised: chromosomes (P, 19) give arrays (P, N).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tfs_pattern_gen.core.tfs import I_T2, LegTrajectory, leg_trajectory

G = 9.81


class _Link(Protocol):
    @property
    def mass_kg(self) -> float: ...
    @property
    def length_m(self) -> float: ...
    @property
    def inertia_kg_m2(self) -> float: ...
    @property
    def com_offset_m(self) -> float: ...


class _Foot(Protocol):
    @property
    def mass_kg(self) -> float: ...
    @property
    def inertia_kg_m2(self) -> float: ...
    @property
    def toe_length_m(self) -> float: ...
    @property
    def heel_length_m(self) -> float: ...
    @property
    def height_m(self) -> float: ...
    @property
    def com_offset_x_m(self) -> float: ...
    @property
    def com_height_m(self) -> float: ...


class RobotLike(Protocol):
    """The fields of ``mujoco_bridge.core.robot.RobotSpec`` used here (read-only, so frozen dataclasses match)."""

    @property
    def trunk(self) -> _Link: ...
    @property
    def thigh(self) -> _Link: ...
    @property
    def shank(self) -> _Link: ...
    @property
    def foot(self) -> _Foot: ...


Array = NDArray[np.float64]


@dataclass(frozen=True)
class PlannedStep:
    """One planned step for a population; arrays (P, N) unless noted. Positions in m from the stance ankle."""

    s: Array  # step time (N,), s = 0 at lift-off of the swing foot; planned touch-down at Ts
    dt: float
    step_period_s: float
    in_step: NDArray[np.bool_]  # (N,) samples with s <= Ts (the single-support step)
    com_pos: Array  # (P, 7, 2, N) link CoMs x/z: trunk, st thigh, st shank, sw thigh, sw shank, sw foot, st foot
    com_acc: Array  # (P, 7, 2, N)
    ang_mom_rate: Array  # (P, 7, N) dH_Gi/dt (eq 4.2, planar: I alpha)
    cg_pos: Array  # (P, 2, N)
    cg_vel: Array  # (P, 2, N)
    trunk_vel_x: Array  # (P, N) horizontal trunk (hip) velocity
    ankle_torque: Array  # (P, N) tau_13, eq 3.15
    zmp_x: Array  # (P, N) eq 4.1, horizontal, from the stance ankle
    swing_height: Array  # (P, N) swing sole above the terrain plane (normal distance)
    swing_vel_t: Array  # (P, N) swing foot velocity along the terrain (forward +)
    swing_vel_n: Array  # (P, N) swing foot velocity normal to the terrain (up +)
    swing_along: Array  # (P, N) swing ankle position along the terrain
    touchdown_s: Array  # (P,) step time at which the swing sole reaches the ground (nan: never)
    touchdown_error_s: Array  # (P,) t_d - t2 (nan: never)
    step_length_m: Array  # (P,) ankle-to-ankle distance along the terrain at touch-down
    cg_cross_s: Array  # (P,) step time the CG crosses X = 0 (over the stance ankle); nan: never
    foot_center_x: float  # horizontal position of the stance foot-print centre
    foot_length_x: float  # horizontal length of the stance foot-print
    com_vel: Array | None = None  # (P, 7, 2, N), as com_pos (the frontal plan, core/planned_frontal.py, needs it)


def _segment(phi: Array, phid: Array, phidd: Array, length: float) -> Array:
    """Vector -L (sin phi, cos phi) from a joint along a link of pitch phi, with d/dt and d2/dt2.

    Returns (3, 2, ...): [pos, vel, acc] x [x, z].
    """
    s, c = np.sin(phi), np.cos(phi)
    pos = np.stack([-length * s, -length * c])
    vel = np.stack([-length * phid * c, length * phid * s])
    acc = np.stack([
        -length * (phidd * c - phid**2 * s),
        length * (phidd * s + phid**2 * c),
    ])
    return np.stack([pos, vel, acc])


def _first_crossing_down(y: Array, s: Array, start: NDArray[np.int_]) -> Array:
    """First s (interpolated) at index >= start where y goes from > 0 to <= 0; nan if none."""
    n = y.shape[-1]
    idx = np.arange(n - 1)
    hit = (y[:, :-1] > 0) & (y[:, 1:] <= 0) & (idx[None, :] >= start[:, None])
    any_hit = hit.any(axis=1)
    k = np.argmax(hit, axis=1)
    rows = np.arange(y.shape[0])
    y0, y1 = y[rows, k], y[rows, k + 1]
    frac = np.where(y0 != y1, y0 / np.where(y0 != y1, y0 - y1, 1.0), 0.0)
    out = s[k] + frac * (s[k + 1] - s[k])
    return np.where(any_hit, out, np.nan)


def _first_crossing_up(y: Array, s: Array) -> Array:
    return _first_crossing_down(-y, s, np.zeros(y.shape[0], dtype=int))


def _interp_rows(values: Array, s: Array, at: Array) -> Array:
    """values (P, N) at step times at (P,), linear; nan where at is nan."""
    ok = np.isfinite(at)
    pos = np.clip(np.where(ok, at, s[0]), s[0], s[-1])
    k = np.clip(np.searchsorted(s, pos) - 1, 0, s.size - 2)
    rows = np.arange(values.shape[0])
    frac = (pos - s[k]) / (s[k + 1] - s[k])
    out = values[rows, k] * (1 - frac) + values[rows, k + 1] * frac
    return np.where(ok, out, np.nan)


def plan_step(
    x: ArrayLike,
    omega_h: float,
    robot: RobotLike,
    slope_rad: float = 0.0,
    n_samples: int = 100,
    extend: float = 0.3,
    r_stance: float = 1.0,
    r_swing: float = 1.0,
) -> PlannedStep:
    """Planned motion of the left-support step for chromosomes x (P, 19) or (19,)."""
    x = np.atleast_2d(np.asarray(x, dtype=float))
    ts = float(np.pi / omega_h)
    s = np.linspace(0.0, (1.0 + extend) * ts, round(n_samples * (1.0 + extend)) + 1)
    dt = float(s[1] - s[0])
    t = x[:, I_T2, None] - ts + s[None, :]  # cycle time of each sample
    right = leg_trajectory(x, omega_h, t)  # swing leg
    left = leg_trajectory(x, omega_h, t + ts)  # stance leg

    def angles(leg: LegTrajectory, r: float) -> tuple[Array, Array]:
        h = np.stack([leg.hip_offset + r * leg.hip, r * leg.hip_d, r * leg.hip_dd])
        k = np.stack([leg.knee_offset + r * leg.knee, r * leg.knee_d, r * leg.knee_dd])
        return h, h + k  # thigh and shank world pitch (trunk upright), with derivatives

    th_s, sh_s = angles(left, r_stance)
    th_w, sh_w = angles(right, r_swing)
    l1, l2 = robot.thigh.length_m, robot.shank.length_m
    c1, c2 = robot.thigh.com_offset_m, robot.shank.com_offset_m

    # Stance chain from the ankle up: ankle = hip + thigh + shank vectors.
    st_thigh = _segment(th_s[0], th_s[1], th_s[2], l1)
    st_shank = _segment(sh_s[0], sh_s[1], sh_s[2], l2)
    hip = -(st_thigh + st_shank)
    trunk = hip.copy()
    trunk[0, 1] += robot.trunk.com_offset_m
    p_st_thigh = hip + _segment(th_s[0], th_s[1], th_s[2], c1)
    p_st_shank = hip + st_thigh + _segment(sh_s[0], sh_s[1], sh_s[2], c2)
    p_sw_thigh = hip + _segment(th_w[0], th_w[1], th_w[2], c1)
    sw_knee = hip + _segment(th_w[0], th_w[1], th_w[2], l1)
    p_sw_shank = sw_knee + _segment(sh_w[0], sh_w[1], sh_w[2], c2)
    sw_ankle = sw_knee + _segment(sh_w[0], sh_w[1], sh_w[2], l2)

    # Both soles parallel to the terrain: tangent u, normal n.
    u = np.array([np.cos(slope_rad), np.sin(slope_rad)])
    nrm = np.array([-np.sin(slope_rad), np.cos(slope_rad)])
    f = robot.foot
    foot_com = f.com_offset_x_m * u + (f.com_height_m - f.height_m) * nrm
    p_sw_foot = sw_ankle.copy()
    p_sw_foot[0] += foot_com[:, None, None]
    p_st_foot = np.zeros_like(sw_ankle)
    p_st_foot[0] += foot_com[:, None, None]

    pos = np.stack([trunk, p_st_thigh, p_st_shank, p_sw_thigh, p_sw_shank, p_sw_foot, p_st_foot], axis=2)
    # pos: (3 derivs, 2 xz, 7 links, P, N) -> (P, 7, 2, N)
    com_pos, com_vel, com_acc = (pos[i].transpose(2, 1, 0, 3) for i in range(3))
    masses = np.array([robot.trunk.mass_kg, robot.thigh.mass_kg, robot.shank.mass_kg,
                       robot.thigh.mass_kg, robot.shank.mass_kg, f.mass_kg, f.mass_kg])
    inertia = np.array([robot.trunk.inertia_kg_m2, robot.thigh.inertia_kg_m2, robot.shank.inertia_kg_m2,
                        robot.thigh.inertia_kg_m2, robot.shank.inertia_kg_m2, f.inertia_kg_m2,
                        f.inertia_kg_m2])
    zero = np.zeros_like(th_s[2])
    alpha = np.stack([zero, th_s[2], sh_s[2], th_w[2], sh_w[2], zero, zero], axis=1)  # (P, 7, N)
    hdot = inertia[None, :, None] * alpha  # eq 4.2, planar

    m = masses[None, :, None]
    xg, zg = com_pos[:, :, 0], com_pos[:, :, 1]
    ax, az = com_acc[:, :, 0], com_acc[:, :, 1]
    # eq 3.15 about the stance ankle, over the links it carries (all but the stance foot).
    terms = m * xg * G - (hdot + m * (zg * ax - xg * az))
    ankle_torque = terms[:, :6].sum(axis=1)
    # eq 4.1 with all links, moments about the ground point O' under the stance ankle.
    o = -f.height_m * nrm
    xo, zo = xg - o[0], zg - o[1]
    num = (m * xo * G - (hdot + m * (zo * ax - xo * az))).sum(axis=1)
    den = (m * (G + az)).sum(axis=1)
    zmp_x = o[0] + num / den

    mtot = masses.sum()
    cg_pos = (m[:, :, None] * com_pos).sum(axis=1) / mtot
    cg_vel = (m[:, :, None] * com_vel).sum(axis=1) / mtot

    swing_height = nrm[0] * sw_ankle[0, 0] + nrm[1] * sw_ankle[0, 1]
    swing_along = u[0] * sw_ankle[0, 0] + u[1] * sw_ankle[0, 1]
    swing_vel_t = u[0] * sw_ankle[1, 0] + u[1] * sw_ankle[1, 1]
    swing_vel_n = nrm[0] * sw_ankle[1, 0] + nrm[1] * sw_ankle[1, 1]

    # Touch-down: the first descent to the ground after the highest point of the swing.
    in_step = s <= ts + 1e-12
    peak = np.argmax(np.where(in_step[None, :], swing_height, -np.inf), axis=1)
    td = _first_crossing_down(swing_height, s, peak)
    step_length = _interp_rows(swing_along, s, td)
    cg_cross = _first_crossing_up(cg_pos[:, 0], s)

    foot_center_x = 0.5 * (f.toe_length_m - f.heel_length_m) * u[0] + o[0]
    return PlannedStep(
        s=s, dt=dt, step_period_s=ts, in_step=in_step, com_pos=com_pos, com_acc=com_acc,
        ang_mom_rate=hdot, cg_pos=cg_pos, cg_vel=cg_vel, trunk_vel_x=hip[1, 0],
        ankle_torque=ankle_torque, zmp_x=zmp_x, swing_height=swing_height, swing_vel_t=swing_vel_t,
        swing_vel_n=swing_vel_n, swing_along=swing_along, touchdown_s=td, touchdown_error_s=td - ts,
        step_length_m=step_length, cg_cross_s=cg_cross, foot_center_x=float(foot_center_x),
        foot_length_x=float((f.toe_length_m + f.heel_length_m) * u[0]), com_vel=com_vel,
    )


def planned_mujoco_state(
    x: ArrayLike,
    omega_h: float,
    robot: RobotLike,
    s: ArrayLike,
    slope_rad: float = 0.0,
) -> tuple[Array, Array, Array]:
    """qpos, qvel, qacc (N, 9) of the generated MJCF for the planned left-support step at step times s.

    Same motion as `plan_step` (cycle time ``t2 - Ts + s``, R = 1): trunk
    upright, left (stance) foot flat with its sole point under the ankle at
    the world origin, right (swing) sole parallel to the terrain. Layout
    ``[root_x, root_z, root_pitch, left hip/knee/ankle, right hip/knee/ankle]``
    (mujoco_bridge.core.mjcf), root = the hip axis.
    """
    from tfs_pattern_gen.core.tfs import sagittal_trajectories

    xv = np.asarray(x, dtype=float).reshape(-1)
    ts = float(np.pi / omega_h)
    s = np.atleast_1d(np.asarray(s, dtype=float))
    jt = sagittal_trajectories(xv, omega_h, xv[I_T2] - ts + s, slope_rad=slope_rad)
    q, qd, qdd = jt.q, jt.qd, jt.qdd  # (6, N)
    th = np.stack([q[0], qd[0], qdd[0]])
    sh = np.stack([q[0] + q[1], qd[0] + qd[1], qdd[0] + qdd[1]])
    hip = -(_segment(th[0], th[1], th[2], robot.thigh.length_m)
            + _segment(sh[0], sh[1], sh[2], robot.shank.length_m))  # (3, 2, N)
    ankle = robot.foot.height_m * np.array([-np.sin(slope_rad), np.cos(slope_rad)])
    hip[0] += ankle[:, None]
    n = s.size
    out = []
    for d in range(3):
        state = np.zeros((n, 9))
        state[:, 0:2] = hip[d].T
        state[:, 3:9] = (q, qd, qdd)[d].T
        out.append(state)
    return out[0], out[1], out[2]

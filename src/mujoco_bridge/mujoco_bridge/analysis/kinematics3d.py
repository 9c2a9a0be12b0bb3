"""3D forward kinematics of a floating-base biped from recorded joint angles and trunk pose.

Same chain as ``core.mjcf`` for ``model: 3d``: the trunk frame's origin is the hip centre;
per leg the hip joint sits ``hip_spacing_m / 2`` to the side, where yaw (z), roll (x) and
pitch (y) turn the thigh in that order (R_hz R_hx R_hy, thesis 6.1); the knee (y) is
``thigh.length_m`` down the thigh, the ankle pitch (y) then roll (x) ``shank.length_m`` down
the shank. Vectorised over samples: every array's first axis is time.

``sagittal`` projects the points onto x-z as the planar analysis's ``Skeleton``, so the
sagittal events and plots run unchanged on a 3D bag.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.analysis.kinematics import LegPoints, Skeleton
from mujoco_bridge.core.robot import FEET, RobotSpec

Array = NDArray[np.float64]


def quat_matrix(quat_wxyz: Array) -> Array:
    """(N, 3, 3) rotation matrices of (N, 4) quaternions w, x, y, z (normalised here)."""
    q = quat_wxyz / np.linalg.norm(quat_wxyz, axis=1, keepdims=True)
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1),
    ], axis=1)


def axis_matrix(axis: int, angle: Array) -> Array:
    """(N, 3, 3) rotations by ``angle`` about coordinate axis 0 (x), 1 (y) or 2 (z)."""
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros((angle.size, 3, 3))
    i, j = [k for k in range(3) if k != axis]
    out[:, axis, axis] = 1.0
    out[:, i, i] = c
    out[:, j, j] = c
    # x: (y, z) -> (c y - s z, s y + c z); y: (x, z) -> (c x + s z, -s x + c z); z as x.
    sign = -1.0 if axis == 1 else 1.0
    out[:, i, j] = -sign * s
    out[:, j, i] = sign * s
    return out


def euler_zyx(quat_wxyz: Array) -> tuple[Array, Array, Array]:
    """(roll, pitch, yaw) per sample, intrinsic z-y-x, as ``core.sim.euler_from_quat_wxyz``."""
    w, x, y, z = (quat_wxyz[:, k] for k in range(4))
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def _apply(rot: Array, origin: Array, local: tuple[float, float, float]) -> Array:
    """World position of a frame-local point: origin + R @ local, per sample."""
    return origin + rot @ np.asarray(local, dtype=np.float64)


@dataclass
class Leg3D:
    """World x, y, z (N, 3) of one leg's joints and sole points; the foot's orientation."""

    hip: Array  # the hip joint (the three hip axes meet there)
    knee: Array
    ankle: Array  # ankle pitch and roll axes
    heel: Array  # sole points (bottoms of the contact spheres) on the foot's centre line
    toe: Array
    sole_inner: Array  # sole edge below the ankle, towards the body's midline
    sole_outer: Array
    foot_rot: Array  # (N, 3, 3) foot frame in world


@dataclass
class Skeleton3D:
    """World points of the whole robot per sample."""

    hip_centre: Array  # (N, 3) the trunk frame's origin
    trunk_top: Array
    trunk_rot: Array  # (N, 3, 3)
    legs: dict[str, Leg3D]


def skeleton_3d(robot: RobotSpec, position_m: Array, quat_wxyz: Array, joints: dict[str, Array]) -> Skeleton3D:
    """Link points from the trunk pose (hip centre position, orientation) and joint angles by name."""
    trunk = quat_matrix(quat_wxyz)
    top = _apply(trunk, position_m, (0.0, 0.0, robot.trunk.length_m))
    ft = robot.foot
    legs = {}
    for side in FEET:
        lateral = 0.5 * robot.hip_spacing_m * (1.0 if side == "left" else -1.0)
        hip = _apply(trunk, position_m, (0.0, lateral, 0.0))
        thigh = trunk @ axis_matrix(2, joints[f"{side}_hip_yaw"]) @ axis_matrix(0, joints[f"{side}_hip_roll"]) \
            @ axis_matrix(1, joints[f"{side}_hip"])
        knee = _apply(thigh, hip, (0.0, 0.0, -robot.thigh.length_m))
        shank = thigh @ axis_matrix(1, joints[f"{side}_knee"])
        ankle = _apply(shank, knee, (0.0, 0.0, -robot.shank.length_m))
        foot = shank @ axis_matrix(1, joints[f"{side}_ankle"]) @ axis_matrix(0, joints[f"{side}_ankle_roll"])
        inward = -1.0 if side == "left" else 1.0  # towards y = 0 of the trunk, as core.mjcf's inner points
        half_w = 0.5 * ft.width_m
        legs[side] = Leg3D(
            hip=hip, knee=knee, ankle=ankle,
            heel=_apply(foot, ankle, (-ft.heel_length_m, 0.0, -ft.height_m)),
            toe=_apply(foot, ankle, (ft.toe_length_m, 0.0, -ft.height_m)),
            sole_inner=_apply(foot, ankle, (0.0, inward * half_w, -ft.height_m)),
            sole_outer=_apply(foot, ankle, (0.0, -inward * half_w, -ft.height_m)),
            foot_rot=foot,
        )
    return Skeleton3D(position_m, top, trunk, legs)


def sagittal(sk: Skeleton3D) -> Skeleton:
    """The x-z projection, as the planar ``skeleton`` gives it (foot pitch: the sole's x axis in x-z)."""
    xz = [0, 2]
    legs = {}
    for side, leg in sk.legs.items():
        sole_x = leg.foot_rot[:, :, 0]  # the foot's x axis in world
        pitch = np.arctan2(-sole_x[:, 2], sole_x[:, 0])  # positive = toe down, as a turn about +y
        legs[side] = LegPoints(leg.knee[:, xz], leg.ankle[:, xz], leg.heel[:, xz], leg.toe[:, xz], pitch)
    return Skeleton(sk.hip_centre[:, xz], sk.trunk_top[:, xz], legs)

"""Sagittal forward kinematics from recorded joint angles and trunk pose (no MuJoCo needed).

Same chain as ``core.mjcf``: the trunk frame origin is the hip axis; every
hinge turns about +y, so an absolute link angle phi (positive = distal end
backward for a leg link, trunk top forward) maps a link-local point
(px, pz) to (px cos phi + pz sin phi, -px sin phi + pz cos phi).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.core.robot import FEET, RobotSpec

Array = NDArray[np.float64]


def rotate(px: float | Array, pz: float | Array, phi: Array) -> tuple[Array, Array]:
    """World-frame offset of link-local point (px, pz) for link angle ``phi`` about +y."""
    c, s = np.cos(phi), np.sin(phi)
    return px * c + pz * s, -px * s + pz * c


@dataclass
class LegPoints:
    """World x/z (arrays, one entry per sample) of one leg's joints and sole corners."""

    knee: Array  # (N, 2)
    ankle: Array
    heel: Array  # sole corners (contact-sphere bottoms)
    toe: Array
    foot_pitch: Array  # absolute foot angle, positive = toe down


@dataclass
class Skeleton:
    """Sagittal points of the whole robot per sample."""

    hip: Array  # (N, 2)
    trunk_top: Array
    legs: dict[str, LegPoints]


def trunk_pitch(quat_xyzw: Array) -> Array:
    """Pitch about +y of a planar trunk quaternion (positive = leaning forward)."""
    return 2.0 * np.arctan2(quat_xyzw[:, 1], quat_xyzw[:, 3])


def skeleton(robot: RobotSpec, hip_xz: Array, pitch: Array, joints: dict[str, Array]) -> Skeleton:
    """Link positions from the hip position, trunk pitch and joint angles keyed by joint name."""
    l1, l2, ft = robot.thigh.length_m, robot.shank.length_m, robot.foot
    top = hip_xz + np.stack(rotate(0.0, robot.trunk.length_m, pitch), axis=1)
    legs = {}
    for side in FEET:
        phi1 = pitch + joints[f"{side}_hip"]
        knee = hip_xz + np.stack(rotate(0.0, -l1, phi1), axis=1)
        phi2 = phi1 + joints[f"{side}_knee"]
        ankle = knee + np.stack(rotate(0.0, -l2, phi2), axis=1)
        phi3 = phi2 + joints[f"{side}_ankle"]
        heel = ankle + np.stack(rotate(-ft.heel_length_m, -ft.height_m, phi3), axis=1)
        toe = ankle + np.stack(rotate(ft.toe_length_m, -ft.height_m, phi3), axis=1)
        legs[side] = LegPoints(knee, ankle, heel, toe, phi3)
    return Skeleton(hip_xz, top, legs)

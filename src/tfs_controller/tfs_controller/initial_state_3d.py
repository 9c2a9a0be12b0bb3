"""The touch-down start of a 3D episode: the planar start (episode.initial_state) plus the
lateral state (thesis 6.3.1: "initial conditions set at theta_r = 0, theta_r_dot = 1.32 rad/s").

The right foot has just touched down, so the stance-sense roll (trunk over the stance foot,
core.walking3d) is the right hip roll. Both legs are parallel (eq 6.6) at that roll, both soles
level (ankle roll = minus hip roll), the trunk upright. The stance leg turns rigidly about its
ankle at the given roll rate, so the hip moves sideways at ``-h cos(a) a_dot`` (``h`` the hip's
height above the stance ankle); the swing leg turns at the same rate about the hip, which keeps
its foot still sideways (it only lifts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.core.mjcf import joint_qpos_order, root_size
from mujoco_bridge.core.robot import FEET, RobotSpec

# HOAP-I's start in the thesis (6.3.1).
THESIS_ROLL_RATE_RAD_S = 1.32
G = 9.81


def com_height_m(robot: RobotSpec) -> float:
    """Whole-body CoM height standing (legs straight, soles flat)."""
    foot, shank, thigh, trunk = robot.foot, robot.shank, robot.thigh, robot.trunk
    ankle = foot.height_m
    knee = ankle + shank.length_m
    hip = knee + thigh.length_m
    legs = (foot.mass_kg * foot.com_height_m + shank.mass_kg * (knee - shank.com_offset_m)
            + thigh.mass_kg * (hip - thigh.com_offset_m))
    return (2.0 * legs + trunk.mass_kg * (hip + trunk.com_offset_m)) / robot.total_mass_kg()


def natural_roll_rate_rad_s(robot: RobotSpec, step_period_s: float) -> float:
    """The start roll rate with which a linear inverted pendulum on the stance foot, starting at the
    midline (half the hip spacing from the ankle), comes to rest over the ankle at mid-step:
    ``v = w0 d / tanh(w0 T / 2)``, ``w0 = sqrt(g / z_com)``, as a hip roll rate ``v / h``.
    For hoap1 this is 1.31 rad/s at hoap1_fit's 7.0 rad/s (the thesis: 1.32, 6.3.1), 1.13 at x_hoap's 3.2."""
    z = com_height_m(robot)
    w0 = math.sqrt(G / z)
    d = 0.5 * robot.hip_spacing_m
    h = robot.foot.height_m + robot.shank.length_m + robot.thigh.length_m
    return w0 * d / math.tanh(0.5 * w0 * step_period_s) / (h - robot.foot.height_m)


@dataclass(frozen=True)
class LateralStart:
    """Stance-sense hip roll (rad) and its rate (rad/s) at the first touch-down."""

    hip_roll_rad: float = 0.0
    hip_roll_rate_rad_s: float = THESIS_ROLL_RATE_RAD_S

    def __post_init__(self) -> None:
        if not (math.isfinite(self.hip_roll_rad) and abs(self.hip_roll_rad) < 0.6):
            raise ValueError(f"start hip roll must be finite and within +-0.6 rad, got {self.hip_roll_rad}")
        if not (math.isfinite(self.hip_roll_rate_rad_s) and abs(self.hip_roll_rate_rad_s) <= 10.0):
            raise ValueError(f"start hip roll rate must be finite and within +-10 rad/s, got "
                             f"{self.hip_roll_rate_rad_s}")

    @classmethod
    def from_pattern_meta(cls, meta: dict) -> LateralStart | None:
        """The start a pattern file names (``start_hip_roll_rad``, ``start_roll_rate_rad_s``, as the
        basic-pattern searches write them), else None (the robot's natural one)."""
        if "start_roll_rate_rad_s" not in meta:
            return None
        return cls(float(meta.get("start_hip_roll_rad", 0.0)), float(meta["start_roll_rate_rad_s"]))


def initial_state_3d(robot: RobotSpec, planar_qpos: NDArray[np.float64], planar_qvel: NDArray[np.float64],
                     ankle_z_m: float, lateral: LateralStart) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(qpos, qvel) of the 3D model from the planar start and the lateral state (module docstring).

    ``planar_qpos`` / ``planar_qvel``: ``[root_x, root_z, pitch, six joints]`` and rates, the
    joints in JOINT_NAMES order; ``ankle_z_m`` the stance ankle's height.
    """
    n_q, n_v = root_size(robot)
    order = joint_qpos_order(robot)
    qpos = np.zeros(n_q + len(order))
    qvel = np.zeros(n_v + len(order))
    # The right leg stands: +1 joint roll per unit of stance-sense roll (core.walking3d.stance_sign).
    a, a_dot = lateral.hip_roll_rad, lateral.hip_roll_rate_rad_s
    h = float(planar_qpos[1]) - ankle_z_m
    qpos[0] = planar_qpos[0]
    qpos[1] = -h * math.sin(a)
    qpos[2] = ankle_z_m + h * math.cos(a)
    qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
    qvel[0] = planar_qvel[0]
    qvel[1] = -h * math.cos(a) * a_dot
    qvel[2] = planar_qvel[1] - h * math.sin(a) * a_dot
    sagittal = dict(zip(robot.joint_names[:6], range(6), strict=True))
    for i, name in enumerate(order):
        if name in sagittal:
            qpos[n_q + i] = planar_qpos[3 + sagittal[name]]
            qvel[n_v + i] = planar_qvel[3 + sagittal[name]]
        elif name.endswith("_hip_roll"):
            qpos[n_q + i], qvel[n_v + i] = a, a_dot
        elif name.endswith("_ankle_roll"):
            qpos[n_q + i], qvel[n_v + i] = -a, -a_dot
    assert all(f"{f}_hip_roll" in order for f in FEET)
    return qpos, qvel


__all__ = ["THESIS_ROLL_RATE_RAD_S", "LateralStart", "initial_state_3d"]

"""Planned motion (eqs 3.15, 4.1) against MuJoCo inverse dynamics on the generated MJCF.

x_sym on nusbip, stance (left) foot fixed flat: qpos/qvel/qacc from the
planned motion, contacts disabled, ``mj_inverse`` gives the generalised force
the motion needs. Its root rows (root_x, root_z slides and the root_pitch
hinge at the hip axis) are the wrench the ground must apply through the
stance foot: the ZMP is where that wrench has no moment, and the stance ankle
torque is ``qfrc_inverse[left_ankle]`` less the ground wrench's moment about
the ankle. Armature and joint damping are motor/joint properties outside
eq 3.15 (they only add to each joint's own row), so they are zeroed here;
``test_armature_and_damping_are_small`` bounds what they add.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mujoco_bridge.core.mjcf import build_model
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_pattern_gen.core.pattern_file import load_pattern
from tfs_pattern_gen.core.planned_motion import plan_step, planned_mujoco_state

OMEGA = 4.36


def _inverse(rigid_only: bool = True):
    robot = load_robot("nusbip")
    x = load_pattern("x_sym").pattern.chromosome
    plan = plan_step(x, OMEGA, robot)
    model = build_model(robot, parse_terrain("flat"))
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    if rigid_only:
        model.dof_armature[:] = 0.0
        model.dof_damping[:] = 0.0
    data = mujoco.MjData(model)
    qpos, qvel, qacc = planned_mujoco_state(x, OMEGA, robot, plan.s)
    ankle_dof = model.jnt_dofadr[model.joint("left_ankle").id]
    ankle_jnt = model.joint("left_ankle").id
    tau, zmp = np.empty(plan.s.size), np.empty(plan.s.size)
    for i in range(plan.s.size):
        data.qpos[:], data.qvel[:], data.qacc[:] = qpos[i], qvel[i], qacc[i]
        mujoco.mj_inverse(model, data)
        fx, fz, my_hip = data.qfrc_inverse[:3]
        hip_x, hip_z = qpos[i, 0], qpos[i, 1]
        # Ground force (fx, fz) at (p, 0) with zero moment there: moment about the hip = my_hip.
        zmp[i] = hip_x + (-hip_z * fx - my_hip) / fz
        ax, _, az = data.xanchor[ankle_jnt]
        moment_at_ankle = (0.0 - az) * fx - (zmp[i] - ax) * fz
        tau[i] = data.qfrc_inverse[ankle_dof] - moment_at_ankle
        if i == 0:  # the stance foot really is fixed flat at the origin
            assert data.xanchor[ankle_jnt] == pytest.approx([0.0, 0.1, robot.foot.height_m], abs=1e-12)
            assert data.xquat[model.body("left_foot").id] == pytest.approx([1, 0, 0, 0], abs=1e-12)
    return plan, tau, zmp


def test_ankle_torque_and_zmp_match_mj_inverse() -> None:
    plan, tau, zmp = _inverse()
    k = plan.in_step
    tau_p, zmp_p = plan.ankle_torque[0, k], plan.zmp_x[0, k]
    assert np.abs(tau[k] - tau_p).max() <= 0.01 * np.abs(tau_p).max()
    assert np.abs(zmp[k] - zmp_p).max() <= 0.01 * np.abs(zmp_p).max()
    assert np.abs(tau_p).max() > 50.0  # a real motion, not a trivial agreement


def test_armature_and_damping_are_small() -> None:
    plan, tau_rigid, _ = _inverse()
    _, tau_full, _ = _inverse(rigid_only=False)
    k = plan.in_step
    assert np.abs(tau_full[k] - tau_rigid[k]).max() < 0.01 * np.abs(tau_rigid[k]).max()

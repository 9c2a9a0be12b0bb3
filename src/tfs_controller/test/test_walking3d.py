"""The 3D controller (thesis 6.1): the coupled trunk equations and a walk of hoap1."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.walking3d import hip_axes, stance_hip_torques, stance_sign
from tfs_controller.episode import run_episode
from tfs_pattern_gen.core.pattern_file import load_pattern

angles = st.floats(-0.5, 0.5)
torques = st.floats(-20.0, 20.0)


def test_with_level_hips_the_coupled_solution_is_the_planar_law() -> None:
    # eq 4.3 line 1: tau_hip_st = -(trunk torque about y) - tau_hip_sw; roll alike about x.
    trunk = np.array([-1.5, -4.0])  # desired (roll, pitch) torque on the trunk
    tau_sw_p, tau_sw_r = 2.0, 0.5
    swing = -(tau_sw_p * hip_axes(0.0, 0.0)[0] + tau_sw_r * hip_axes(0.0, 0.0)[1])[:2]
    tau_p, tau_r = stance_hip_torques(trunk, hip_axes(0.0, 0.0), swing)
    assert math.isclose(tau_p, 4.0 - tau_sw_p) and math.isclose(tau_r, 1.5 - tau_sw_r)


@settings(max_examples=60, deadline=None)
@given(angles, angles, angles, angles, torques, torques, torques, torques)
def test_the_hip_reactions_give_the_trunk_the_torque_asked_for(
        yaw1: float, roll1: float, yaw2: float, roll2: float, tx: float, ty: float, sw_p: float, sw_r: float) -> None:
    # eqs 6.1 and 6.4: every hip joint's reaction about its rotated axis, summed, is the PD's torque.
    a1, a2 = hip_axes(yaw1, roll1), hip_axes(yaw2, roll2)
    swing = -(sw_p * a2[0] + sw_r * a2[1])[:2]
    tau_p, tau_r = stance_hip_torques(np.array([tx, ty]), a1, swing)
    total = -(tau_p * a1[0] + tau_r * a1[1])[:2] + swing
    assert np.allclose(total, [tx, ty], atol=1e-9)


def test_stance_sense_roll_is_minus_the_left_hip_roll() -> None:
    # A positive hip roll swings the foot to +y: the trunk over the left foot is a negative left roll.
    assert stance_sign(0) == -1.0 and stance_sign(1) == 1.0


def test_hoap1_walks_its_own_pattern_with_the_trunk_upright_in_both_planes() -> None:
    robot, pf = load_robot("hoap1"), load_pattern("hoap1_fit")
    rolls: list[float] = []
    pitches: list[float] = []

    def hook(sim, sensed, ctrl) -> None:  # type: ignore[no-untyped-def]
        truth = sim.ground_truth()
        rolls.append(truth.trunk_roll_rad)
        pitches.append(truth.trunk_pitch_rad)

    result = run_episode(robot, parse_terrain("flat"), pf.pattern, 0.3, 6.0, frontal=pf.frontal, tick_hook=hook)
    assert not result.fell, result.fall_reason
    assert result.touchdowns >= 10 and result.distance_m > 1.0
    assert max(map(abs, rolls)) < 0.1 and max(map(abs, pitches)) < 0.1

"""The 3D controller (thesis 6.1): the coupled trunk equations and a walk of hoap1."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.walking3d import (
    HEADING_LIMIT_RAD,
    HIP_YAW,
    WalkingController3D,
    check_heading_gain,
    frontal_index,
    hip_axes,
    stance_hip_torques,
    stance_sign,
)
from tfs_controller.episode import make_controller, run_episode
from tfs_controller.initial_state_3d import LateralStart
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


def _quat_of_yaw(yaw: float) -> list[float]:
    return [0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)]  # x, y, z, w


def test_heading_hold_turns_the_swing_hip_yaw_against_the_heading_error() -> None:
    robot, pf = load_robot("hoap1"), load_pattern("hoap1_damping")
    ctrl = make_controller(robot, pf.pattern, frontal=pf.frontal, heading_gain=0.5)
    assert isinstance(ctrl, WalkingController3D)
    ctrl.walk()
    zeros, switches = np.zeros(12), np.zeros(8)
    sw, st = frontal_index(ctrl.support.swing, HIP_YAW), frontal_index(ctrl.stance, HIP_YAW)
    ctrl.torques(zeros, zeros, _quat_of_yaw(0.3), np.zeros(3), switches, 0.001)  # the first tick: the reference
    assert ctrl.heading_ref_rad == pytest.approx(0.3) and ctrl.q_ref[sw] == 0.0
    for yaw, swing_ref in ((0.36, -0.03), (0.2, 0.05), (0.3 + 1.0, -HEADING_LIMIT_RAD), (0.3 - 1.0, HEADING_LIMIT_RAD)):
        tau = ctrl.torques(zeros, zeros, _quat_of_yaw(yaw), np.zeros(3), switches, 0.001)
        assert ctrl.q_ref[sw] == pytest.approx(swing_ref) and ctrl.q_ref[st] == 0.0
        fg = ctrl.frontal_gains
        assert tau[sw] == pytest.approx(fg.hip_yaw_kp_nm_rad * swing_ref) and tau[st] == 0.0


def test_without_heading_gain_the_hip_yaws_are_eq_6_7() -> None:
    robot, pf = load_robot("hoap1"), load_pattern("hoap1_damping")
    ctrl = make_controller(robot, pf.pattern, frontal=pf.frontal)
    ctrl.walk()
    q, qd = np.linspace(-0.1, 0.1, 12), np.linspace(0.2, -0.2, 12)
    tau = ctrl.torques(q, qd, _quat_of_yaw(0.4), np.zeros(3), np.zeros(8), 0.001)
    fg = ctrl.frontal_gains  # type: ignore[attr-defined]
    for leg in (0, 1):
        i = frontal_index(leg, HIP_YAW)
        assert tau[i] == -fg.hip_yaw_kp_nm_rad * q[i] - fg.hip_yaw_kd_nm_s_rad * qd[i]


@pytest.mark.parametrize("gain", [-0.1, 1.5, math.nan])
def test_a_heading_gain_out_of_range_is_refused(gain: float) -> None:
    with pytest.raises(ValueError, match="heading_gain"):
        check_heading_gain(gain)
    robot, pf = load_robot("hoap1"), load_pattern("hoap1_damping")
    with pytest.raises(ValueError, match="heading_gain"):
        make_controller(robot, pf.pattern, frontal=pf.frontal, heading_gain=gain)


def test_a_planar_robot_takes_no_heading_gain() -> None:
    with pytest.raises(ValueError, match="planar"):
        make_controller(load_robot("nusbip"), load_pattern("x_sym").pattern, heading_gain=0.5)


def test_heading_hold_keeps_a_walk_on_its_start_heading() -> None:
    # Eq 6.7 alone lets hoap1_damping's heading wander (README, 3D walking); the hold turns each
    # step back. The trunk's yaw rocks within a step: its 1-s mean is the heading.
    robot, pf = load_robot("hoap1"), load_pattern("hoap1_damping")
    worst: dict[float, float] = {}
    for gain in (0.0, 0.5):
        yaw: list[float] = []

        def hook(sim, sensed, ctrl, yaw: list[float] = yaw) -> None:  # type: ignore[no-untyped-def]
            w, x, y, z = sim.ground_truth().trunk_quat_wxyz
            yaw.append(math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)))

        result = run_episode(robot, parse_terrain("flat"), pf.pattern, 0.3, 60.0, frontal=pf.frontal,
                             lateral=LateralStart.from_pattern_meta(pf.meta), heading_gain=gain, tick_hook=hook)
        assert not result.fell, (gain, result.fall_reason)
        heading = np.convolve(np.unwrap(yaw), np.ones(1000) / 1000, mode="valid")  # 1-s means, 1 kHz ticks
        worst[gain] = float(np.max(np.abs(heading)))
    assert worst[0.5] < math.radians(4.0) and worst[0.5] < 0.25 * worst[0.0], worst  # measured 2.5 and 25.5 deg

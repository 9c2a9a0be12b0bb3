"""BipedSim: clock, torque limits, sensing, ground truth."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from mujoco_bridge.core.pushes import Push, PushSchedule
from mujoco_bridge.core.robot import CONTACT_POINTS, load_robot
from mujoco_bridge.core.sim import BipedSim, SimConfig
from mujoco_bridge.core.terrain import parse_terrain


@pytest.fixture(scope="module")
def robot():  # type: ignore[no-untyped-def]
    return load_robot("nusbip")


def test_control_period_must_be_whole_physics_steps() -> None:
    assert SimConfig(1000.0, 0.0005).substeps == 2
    with pytest.raises(ValueError, match="whole number"):
        SimConfig(1000.0, 0.0003)
    with pytest.raises(ValueError):
        SimConfig(float("nan"), 0.0005)


def test_clock_counts_ticks_and_never_rewinds_on_reset(robot) -> None:  # type: ignore[no-untyped-def]
    sim = BipedSim(robot, parse_terrain("flat"))
    for _ in range(100):
        sim.step(np.zeros(6))
    assert sim.clock_ns == 100_000_000 and sim.tick == 100
    sim.reset()
    assert sim.episode_time_s == 0.0
    assert sim.clock_ns == 100_000_000
    sim.step(np.zeros(6))
    assert sim.clock_ns == 101_000_000


def test_torques_are_clamped_to_the_robot_file_limits(robot) -> None:  # type: ignore[no-untyped-def]
    sim = BipedSim(robot, parse_terrain("flat"))
    sim.step(np.full(6, 1e6))
    assert np.allclose(sim.sense().joint_effort_nm, robot.torque_limits())
    sim.step(np.full(6, -1e6))
    assert np.allclose(sim.sense().joint_effort_nm, -robot.torque_limits())


def test_standing_at_rest_touches_on_all_eight_points_and_weight_is_carried(robot) -> None:  # type: ignore[no-untyped-def]
    sim = BipedSim(robot, parse_terrain("flat"))
    for _ in range(20):
        sim.step(np.zeros(6))
    s = sim.sense()
    assert s.contact_normal_force_n.shape == (len(CONTACT_POINTS),)
    assert np.all(s.contact_normal_force_n > 1.0)
    g = sim.ground_truth()
    total_fz = g.foot_force_n["left"][2] + g.foot_force_n["right"][2]
    assert total_fz == pytest.approx(robot.total_mass_kg() * 9.81, rel=0.05)
    assert not g.non_foot_contact
    # A resting IMU reads gravity's reaction, upward.
    assert s.imu_linear_acceleration_m_s2[2] == pytest.approx(9.81, abs=0.5)


def test_scripted_push_is_applied_only_in_its_window(robot) -> None:  # type: ignore[no-untyped-def]
    sim = BipedSim(robot, parse_terrain("flat"), pushes=PushSchedule([Push(0.01, 0.02, 30.0)]))
    forces = []
    for _ in range(30):
        sim.step(np.zeros(6))
        forces.append(sim.ground_truth().push_force_n)
    assert forces[5] == 0.0 and forces[14] == 30.0 and forces[25] == 0.0


def test_a_fall_shows_as_non_foot_contact(robot) -> None:  # type: ignore[no-untyped-def]
    sim = BipedSim(robot, parse_terrain("flat"))
    for _ in range(3000):  # limp: the robot folds onto the ground
        sim.step(np.zeros(6))
    assert sim.ground_truth().non_foot_contact
    assert sim.warnings() == {}


def _contact_force_sum(sim: BipedSim, foot: str) -> tuple[np.ndarray, np.ndarray]:
    """Reference: every contact of the foot's points, one by one with mj_contactForce."""
    import mujoco

    m, d = sim.model, sim.data
    force, torque = np.zeros(3), np.zeros(3)
    points = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, p) for p in CONTACT_POINTS if p.startswith(foot)}
    anchor = d.xanchor[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{foot}_ankle")]
    local = np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        if c.geom1 in points or c.geom2 in points:
            mujoco.mj_contactForce(m, d, i, local)
            f = c.frame.reshape(3, 3).T @ local[:3] * (1.0 if c.geom2 in points else -1.0)
            force += f
            torque += np.cross(c.pos - anchor, f)
    return force, torque


def test_foot_wrenches_equal_the_sum_of_their_contact_forces(robot) -> None:  # type: ignore[no-untyped-def]
    sim = BipedSim(robot, parse_terrain("slope:5"))
    rng = np.random.default_rng(3)
    for k in range(400):
        sim.step(rng.uniform(-20.0, 20.0, 6))
        if k % 40 == 0:
            g = sim.ground_truth()
            for foot in ("left", "right"):
                f, t = _contact_force_sum(sim, foot)
                assert np.allclose(g.foot_force_n[foot], f, atol=1e-8)
                assert np.allclose(g.foot_torque_nm[foot], t, atol=1e-8)


def test_a_deep_copy_steps_and_senses_its_own_state(robot) -> None:  # type: ignore[no-untyped-def]
    """copy.deepcopy(sim) (the pre-learning search branches an Episode so): the copy's torques reach
    its own MjData and its reading follows it, as the original's do, and neither touches the other."""
    sim = BipedSim(robot, parse_terrain("flat"))
    torques = np.array([5.0, -3.0, 2.0, -5.0, 3.0, -2.0])
    for _ in range(50):
        sim.step(torques)
    held = sim.sense()
    twin = copy.deepcopy(sim)
    assert twin.sense() is not held
    for _ in range(200):
        sim.step(torques)
        twin.step(torques)
    a, b = sim.sense(), twin.sense()
    for name in ("joint_position_rad", "joint_velocity_rad_s", "imu_orientation_xyzw", "contact_normal_force_n",
                 "ankle_force_n"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(sim.data.qpos, twin.data.qpos)
    np.testing.assert_array_equal(twin.data.ctrl, twin.sense().joint_effort_nm)  # the copy's own torques
    twin.step(-torques)  # the copy alone moves on
    assert not np.array_equal(twin.data.qpos, sim.data.qpos)
    r = twin.sense()
    np.testing.assert_array_equal(r.joint_position_rad, twin.data.qpos[twin._qpos_adr])
    assert np.shares_memory(r.joint_position_rad, twin.reading_flat)  # a recorder copies reading_flat

"""The push-force observer (f_t from sensing): its kinematics against MuJoCo's, and its estimate
against the ground-truth push over a walk with pushes."""

from __future__ import annotations

import numpy as np
import pytest

from mujoco_bridge.core.pushes import Push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N, BipedSim
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.push_force import PlanarBody, PushForceObserver
from tfs_controller.core.support import FOOT_SWITCHES
from tfs_controller.episode import run_episode
from tfs_pattern_gen.core.pattern_file import load_pattern


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_centre_of_mass_is_mujocos(seed: int) -> None:
    robot = load_robot("nusbip")
    sim = BipedSim(robot, parse_terrain("flat"))
    rng = np.random.default_rng(seed)
    qpos = sim.data.qpos.copy()
    qpos[2] = rng.uniform(-0.3, 0.3)  # trunk pitch
    qpos[3:] = rng.uniform(-0.5, 0.5, 6)
    sim.reset(qpos)
    body = PlanarBody(robot)
    com = body.com(sim.data.qpos[3:], float(qpos[2]))
    truth = sim.ground_truth().com_position_m
    hip = sim.data.qpos[[0, 1]]
    assert com[0] + hip[0] == pytest.approx(truth[0], abs=1e-6)
    assert com[1] + hip[1] == pytest.approx(truth[2], abs=1e-6)


def test_the_estimate_follows_the_pushes_of_a_walk() -> None:
    robot = load_robot("nusbip")
    obs = PushForceObserver(robot)
    rows: list[tuple[float, float, float]] = []

    def hook(sim, s, ctrl) -> None:  # type: ignore[no-untyped-def]
        closed = s.contact_normal_force_n > CONTACT_THRESHOLD_N
        loaded = [bool(closed[list(FOOT_SWITCHES[leg])].any()) for leg in (0, 1)]
        f = obs.update(s.joint_position_rad, s.joint_velocity_rad_s, ctrl.pitch_rad,
                       float(s.imu_angular_velocity_rad_s[1]), s.ankle_force_n, loaded, ctrl.stance, 0.001)
        rows.append((sim.episode_time_s, f, sim.ground_truth().push_force_n))

    pushes = [Push(2.0, 5.0, 20.0), Push(6.0, 6.8, 40.0), Push(11.2, 11.6, -20.0)]
    res = run_episode(robot, parse_terrain("flat"), load_pattern("x_sym").pattern, 0.8, 12.0, pushes,
                      tick_hook=hook)
    assert not res.fell
    t, est, true = np.array(rows).T
    assert np.sqrt(np.mean((est - true) ** 2)) < 25.0
    quiet = (t > 0.5) & (t < 2.0)
    assert abs(est[quiet].mean()) < 5.0
    for t0, t1, force in ((2.3, 5.0, 20.0), (6.2, 6.8, 40.0), (11.3, 11.6, -20.0)):
        window = (t >= t0) & (t < t1)
        assert est[window].mean() == pytest.approx(force, rel=0.35)


def test_the_touchdown_speed_is_the_centre_of_mass_speed() -> None:
    """V_P at a touch-down (the stride agent's state) is taken from the foot at rest, not the one
    landing: within 0.03 m/s of MuJoCo's centre-of-mass speed (it read 0.12 for 0.55 before)."""
    from tfs_controller.core.stride_sensing import StrideSensing

    robot = load_robot("nusbip")
    sensing = StrideSensing(robot)
    pairs: list[tuple[float, float]] = []
    last: dict[str, object] = {"com": None, "touchdowns": 0}

    def hook(sim, s, ctrl) -> None:  # type: ignore[no-untyped-def]
        closed = s.contact_normal_force_n > CONTACT_THRESHOLD_N
        loaded = [bool(closed[list(FOOT_SWITCHES[leg])].any()) for leg in (0, 1)]
        rate = float(s.imu_angular_velocity_rad_s[1])
        sensing.update(s.joint_position_rad, s.joint_velocity_rad_s, ctrl.pitch_rad, rate, s.ankle_force_n,
                       loaded, ctrl.stance, ctrl.q_ref, 0.0, 0.001)
        com = sim.ground_truth().com_position_m.copy()
        if ctrl.support.touchdowns != last["touchdowns"] and last["com"] is not None:
            state = sensing.touchdown(s.joint_position_rad, s.joint_velocity_rad_s, ctrl.pitch_rad, rate, ctrl.stance)
            pairs.append((state.v_p_mps, (com[0] - last["com"][0]) / 0.001))  # type: ignore[index]
        last["com"], last["touchdowns"] = com, ctrl.support.touchdowns

    run_episode(robot, parse_terrain("flat"), load_pattern("x_sym").pattern, 0.8, 6.0, tick_hook=hook)
    sensed, true = np.array(pairs[2:]).T  # from the third touch-down: the gait has settled
    assert len(sensed) >= 4
    assert np.max(np.abs(sensed - true)) < 0.03, list(zip(sensed, true, strict=True))

"""Episodes: consistent initial state, and a short recorded episode summarised from its bag."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.sim import BipedSim
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import initial_state, run_episode
from tfs_controller.gait_summary import summarize_bag
from tfs_pattern_gen.core.pattern_file import load_pattern


def _velocity(sim: BipedSim, body: str) -> np.ndarray:
    out = np.zeros(6)  # [angular, linear], world frame
    bid = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, body)
    mujoco.mj_objectVelocity(sim.model, sim.data, mujoco.mjtObj.mjOBJ_BODY, bid, out, 0)
    return out


def test_initial_state_has_the_stance_foot_at_rest_and_the_trunk_at_v0() -> None:
    robot, terrain = load_robot("nusbip"), parse_terrain("flat")
    pattern = load_pattern("x_sym").pattern
    sim = BipedSim(robot, terrain)
    qpos, qvel = initial_state(robot, terrain, pattern, 0.9)
    sim.reset(qpos, qvel)
    right = _velocity(sim, "right_foot")
    assert np.allclose(right, 0.0, atol=1e-9)  # stance foot: no slip, no rotation
    left = _velocity(sim, "left_foot")
    assert abs(left[3]) < 1e-9 and abs(left[1]) < 1e-9  # swing foot: no horizontal slip, sole keeps its angle
    assert left[5] >= 0.0  # ... and it lifts rather than digs in
    gt = sim.ground_truth()
    assert gt.trunk_linear_velocity_m_s[0] == pytest.approx(0.9)
    assert gt.trunk_pitch_rad == 0.0 and gt.trunk_pitch_rate_rad_s == 0.0
    # The right sole is on the ground at t = 0.
    zs = [sim.data.geom_xpos[mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_GEOM, g)][2]
          for g in ("right_heel_inner", "right_toe_inner")]
    assert np.allclose(zs, robot.foot.contact_radius_m, atol=5e-4)  # the left sole may be the lower by 0.25 mm


def test_a_short_recorded_episode_walks_and_its_bag_is_complete(tmp_path: Path) -> None:
    robot, terrain = load_robot("nusbip"), parse_terrain("flat")
    pattern = load_pattern("x_sym").pattern
    bag = tmp_path / "walk"
    res = run_episode(robot, terrain, pattern, 0.8, 3.0, bag_dir=bag)
    assert not res.fell and res.touchdowns >= 3
    s = summarize_bag(bag, mass_kg=robot.total_mass_kg(), duration_s=3.0)
    assert not s["fell"]
    assert s["steps"] == res.touchdowns  # the bag's switches give the controller's steps
    assert s["steps"] > 0 and s["distance_m"] > 0.5
    assert s["sim_time_s"] == pytest.approx(3.0)
    counts = s["message_counts"]
    # Every topic once a tick: nothing lost; the robot for ROS tools once, and its tree at 100 Hz.
    assert counts.pop("/robot_description") == 1 and counts.pop("/tf") == 300
    assert set(counts.values()) == {3000}
    assert "/joint_commands" in counts and "/foot_contacts" in counts
    assert s["touchdown_speeds_mps"] == pytest.approx(res.touchdown_speeds_mps, abs=1e-9)
    assert 0.0 < s["cost_of_transport"] < 2.0

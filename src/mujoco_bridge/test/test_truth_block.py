"""MjGather's one-view gather against plain indexing (and its per-array fallback); TruthBlock's
ground truth against BipedSim.ground_truth, tick by tick, planar and 3D."""

from __future__ import annotations

import numpy as np
import pytest

from mujoco_bridge.core.robot import FEET, load_robot
from mujoco_bridge.core.sim import BipedSim
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.core.truth_block import MjGather, TruthBlock


def _walking_sim(robot: str) -> BipedSim:
    sim = BipedSim(load_robot(robot), parse_terrain("flat"))
    rng = np.random.default_rng(3)
    for _ in range(40):  # some motion and contact, so every array holds something
        sim.step(rng.normal(0.0, 2.0, len(sim.joint_names)))
    return sim


@pytest.mark.parametrize("one_view", [True, False])
def test_a_gather_equals_plain_indexing(one_view: bool) -> None:
    sim = _walking_sim("nusbip")
    d = sim.data
    picks = {"a": ("qvel", np.array([2, 0, 1], np.intp)), "b": ("cfrc_ext", np.array([7, 8, 30], np.intp)),
             "c": ("sensordata", np.array([0, 5], np.intp)), "d": ("xpos", np.array([4], np.intp))}
    g = MjGather(d, picks, one_view=one_view)
    row = np.zeros(g.width)
    g.into(row)
    expected = np.concatenate([getattr(d, name).reshape(-1)[idx] for name, idx in picks.values()])
    assert row.tolist() == expected.tolist()
    assert row[g.columns["b"]].tolist() == d.cfrc_ext.reshape(-1)[[7, 8, 30]].tolist()


@pytest.mark.parametrize("robot", ["nusbip", "hoap1"])
def test_block_ground_truth_is_the_per_tick_one(robot: str) -> None:
    sim = _walking_sim(robot)
    block = TruthBlock(sim, 30)
    expected = []
    rng = np.random.default_rng(5)
    for i in range(30):
        block.capture(i)
        expected.append(sim.ground_truth())
        sim.step(rng.normal(0.0, 2.0, len(sim.joint_names)))
    got = block.truth(30)
    for i, gt in enumerate(expected):
        assert got.trunk_position_m[i].tolist() == gt.trunk_position_m.tolist()
        assert got.trunk_quat_wxyz[i].tolist() == gt.trunk_quat_wxyz.tolist()
        assert got.trunk_linear_velocity_m_s[i].tolist() == gt.trunk_linear_velocity_m_s.tolist()
        assert got.trunk_angular_velocity_rad_s[i].tolist() == gt.trunk_angular_velocity_rad_s.tolist()
        assert got.com_position_m[i].tolist() == gt.com_position_m.tolist()
        assert got.push_force_n[i] == gt.push_force_n
        for foot in FEET:
            assert got.foot_force_n[foot][i].tolist() == gt.foot_force_n[foot].tolist()
            assert got.foot_torque_nm[foot][i].tolist() == gt.foot_torque_nm[foot].tolist()

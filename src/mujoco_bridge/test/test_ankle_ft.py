"""The ankle 6-axis force/torque sensors: what they read, in the frame the README states."""

from __future__ import annotations

import numpy as np
import pytest

from mujoco_bridge.core.robot import FEET, load_robot
from mujoco_bridge.core.sim import BipedSim
from mujoco_bridge.core.terrain import parse_terrain

G = 9.81


def test_standing_each_ankle_carries_half_the_weight_above_it() -> None:
    robot = load_robot("nusbip")
    sim = BipedSim(robot, parse_terrain("flat"))
    for _ in range(300):
        sim.step(np.zeros(6))
    s = sim.sense()
    above = (robot.total_mass_kg() - 2 * robot.foot.mass_kg) * G
    assert s.ankle_force_n[:, 2].sum() == pytest.approx(-above, rel=0.02)
    assert s.ankle_force_n[0, 2] == pytest.approx(s.ankle_force_n[1, 2], rel=0.02)


def test_the_ground_reaction_follows_from_the_sensor_and_the_foot_weight() -> None:
    # GRF = -F_sensor - m_foot g (+ m_foot a, small for a resting foot): the world-frame ground
    # truth /<foot>/wrench must agree when the foot is flat and at rest.
    robot = load_robot("nusbip")
    sim = BipedSim(robot, parse_terrain("flat"))
    for _ in range(300):
        sim.step(np.zeros(6))
    s, g = sim.sense(), sim.ground_truth()
    for i, f in enumerate(FEET):
        grf_z = -s.ankle_force_n[i, 2] + robot.foot.mass_kg * G
        assert grf_z == pytest.approx(g.foot_force_n[f][2], rel=0.01)

"""3D robot files and their model: twelve joints, a floating base, a frontal field named when missing."""

from __future__ import annotations

import copy

import mujoco
import numpy as np
import pytest
import yaml

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.mjcf import home_qpos, joint_qpos_order
from mujoco_bridge.core.robot import JOINT_NAMES_3D, ROBOTS_DIR, load_robot, robot_from_dict
from mujoco_bridge.core.sim import BipedSim
from mujoco_bridge.core.terrain import parse_terrain


@pytest.mark.parametrize("name", ["hoap1", "nusbip3d"])
def test_a_3d_robot_has_twelve_joints_on_a_free_base(name: str) -> None:
    robot = load_robot(name)
    sim = BipedSim(robot, parse_terrain("flat"))
    m = sim.model
    assert robot.is_3d and robot.joint_names == JOINT_NAMES_3D
    assert m.nu == 12 and m.nq == 7 + 12 and m.nv == 6 + 12
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert [m.joint(i).name for i in range(1, m.njnt)] == list(joint_qpos_order(robot))
    assert np.isclose(float(m.body_subtreemass[m.body("trunk").id]), robot.total_mass_kg())
    assert np.allclose(sim.data.qpos, home_qpos(robot, parse_terrain("flat")))


def test_hoap1_weighs_6_kg_and_stands_48_cm() -> None:
    robot = load_robot("hoap1")
    height = robot.foot.height_m + robot.shank.length_m + robot.thigh.length_m + robot.trunk.length_m
    assert np.isclose(robot.total_mass_kg(), 6.0, atol=1e-3) and np.isclose(height, 0.48)


def test_the_planar_nusbip_stays_planar() -> None:
    robot = load_robot("nusbip")
    assert not robot.is_3d and len(robot.joint_names) == 6 and BipedSim(robot, parse_terrain("flat")).model.nq == 9


def _hoap() -> dict:
    return yaml.safe_load((ROBOTS_DIR / "hoap1.yaml").read_text())


@pytest.mark.parametrize("path", ["frontal", "frontal.trunk_width_m", "frontal.inertia.shank",
                                  "frontal.inertia.foot.roll_kg_m2", "joints.hip_roll", "joints.ankle_roll"])
def test_a_3d_robot_file_missing_a_frontal_field_is_refused_naming_it(path: str) -> None:
    data = copy.deepcopy(_hoap())
    *parents, leaf = path.split(".")
    node = data
    for key in parents:
        node = node[key]
    del node[leaf]
    with pytest.raises(ConfigError) as err:
        robot_from_dict(data, "hoap1.yaml")
    assert err.value.field == path and "missing" in str(err.value) and "\n" not in str(err.value)


def test_an_unknown_model_and_impossible_inertias_are_refused() -> None:
    data = _hoap()
    with pytest.raises(ConfigError, match="model"):
        robot_from_dict({**data, "model": "4d"}, "x.yaml")
    data["frontal"]["inertia"]["trunk"] = {"roll_kg_m2": 1.0, "yaw_kg_m2": 0.001}
    with pytest.raises(ConfigError, match="triangle"):
        robot_from_dict(data, "x.yaml")

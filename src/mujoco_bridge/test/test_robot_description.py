"""The URDF and /tf tree of every shipped robot file agree with the MJCF the simulation runs."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from mujoco_bridge.core.mjcf import build_model
from mujoco_bridge.core.robot import JOINT_NAMES, ROBOTS_DIR, load_robot
from mujoco_bridge.core.robot_description import TfEncoder, TfTree, build_urdf, cdr_string_message, link_names
from mujoco_bridge.core.terrain import parse_terrain

ROBOT_FILES = sorted(str(p) for p in [*ROBOTS_DIR.glob("*.yaml"), *ROBOTS_DIR.glob("examples/*.yaml")])
TYPES = get_typestore(Stores.ROS2_JAZZY)


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: Path(p).stem)
def test_urdf_compiles_with_the_links_joints_and_masses_of_the_mjcf(path: str) -> None:
    robot = load_robot(path)
    urdf = mujoco.MjModel.from_xml_string(build_urdf(robot))
    mjcf = build_model(robot, parse_terrain("flat"))
    assert [urdf.body(i).name for i in range(1, urdf.nbody)] == list(link_names(robot))
    assert [mjcf.body(i).name for i in range(1, mjcf.nbody)] == list(link_names(robot))
    assert [urdf.joint(i).name for i in range(urdf.njnt)] == list(JOINT_NAMES)
    for name in JOINT_NAMES:
        assert np.allclose(urdf.joint(name).range, mjcf.joint(name).range)
        assert np.allclose(urdf.joint(name).axis, [0, 1, 0])
    assert np.allclose(urdf.body_mass[1:], mjcf.body_mass[1:])
    assert np.allclose(urdf.body_ipos[1:], mjcf.body_ipos[1:])


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: Path(p).stem)
def test_tf_tree_composes_to_mujoco_body_poses(path: str) -> None:
    robot = load_robot(path)
    model = build_model(robot, parse_terrain("flat"))
    data = mujoco.MjData(model)
    tree = TfTree(robot)
    encoder = TfEncoder(tree.parents, tree.children)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = np.r_[rng.uniform(-1, 1), rng.uniform(0.5, 1.0), rng.uniform(-0.5, 0.5), rng.uniform(-0.8, 0.8, 6)]
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        half = 0.5 * q[2]
        tf = tree.transforms(dict(zip(JOINT_NAMES, q[3:], strict=True)), (q[0], 0.0, q[1]),
                             (0.0, np.sin(half), 0.0, np.cos(half)))
        msg = TYPES.deserialize_cdr(encoder.encode(1_234_000_000, tf), "tf2_msgs/msg/TFMessage")  # strict reader
        world = {"world": (np.zeros(3), np.array([1.0, 0, 0, 0]))}
        for t in msg.transforms:
            assert (t.header.stamp.sec, t.header.stamp.nanosec) == (1, 234_000_000)
            p0, q0 = world[t.header.frame_id]
            tr, rot = t.transform.translation, t.transform.rotation
            v, qq = np.zeros(3), np.zeros(4)
            mujoco.mju_rotVecQuat(v, np.array([tr.x, tr.y, tr.z]), q0)
            mujoco.mju_mulQuat(qq, q0, np.array([rot.w, rot.x, rot.y, rot.z]))
            world[t.child_frame_id] = (p0 + v, qq)
        for name in link_names(robot):
            assert np.allclose(world[name][0], data.body(name).xpos, atol=1e-12), name
            assert np.allclose(world[name][1], data.body(name).xquat, atol=1e-12), name


def test_robot_description_message_decodes() -> None:
    text = build_urdf(load_robot("nusbip"))
    assert TYPES.deserialize_cdr(cdr_string_message(text), "std_msgs/msg/String").data == text

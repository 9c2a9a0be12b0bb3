"""The URDF and /tf tree of every shipped robot file agree with the MJCF the simulation runs."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from mujoco_bridge.core.mjcf import build_model, joint_qpos_order, root_size
from mujoco_bridge.core.robot import ROBOTS_DIR, RobotSpec, load_robot
from mujoco_bridge.core.robot_description import (
    TfEncoder,
    TfTree,
    body_names,
    build_urdf,
    cdr_string_message,
    link_names,
)
from mujoco_bridge.core.terrain import parse_terrain

ROBOT_FILES = sorted(str(p) for p in [*ROBOTS_DIR.glob("*.yaml"), *ROBOTS_DIR.glob("examples/*.yaml")])
TYPES = get_typestore(Stores.ROS2_JAZZY)


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: Path(p).stem)
def test_urdf_compiles_with_the_links_joints_and_masses_of_the_mjcf(path: str) -> None:
    robot = load_robot(path)
    urdf = mujoco.MjModel.from_xml_string(build_urdf(robot))
    mjcf = build_model(robot, parse_terrain("flat"))
    assert [urdf.body(i).name for i in range(1, urdf.nbody)] == list(link_names(robot))
    # 3D: the links between two hinges of one MJCF body are frames only (the planar tree has none).
    assert [mjcf.body(i).name for i in range(1, mjcf.nbody)] == list(body_names(robot))
    assert (body_names(robot) == link_names(robot)) == (not robot.is_3d)
    assert [urdf.joint(i).name for i in range(urdf.njnt)] == list(joint_qpos_order(robot))
    assert sorted(joint_qpos_order(robot)) == sorted(robot.joint_names)
    for name in robot.joint_names:
        assert np.allclose(urdf.joint(name).range, mjcf.joint(name).range)
        assert np.allclose(urdf.joint(name).axis, mjcf.joint(name).axis)
    for name in body_names(robot):
        assert urdf.body(name).mass == pytest.approx(mjcf.body(name).mass)
        assert np.allclose(urdf.body(name).ipos, mjcf.body(name).ipos)
        if robot.is_3d:  # the planar model's x/z inertias are placeholders in both
            assert np.allclose(_inertia_tensor(urdf, name), _inertia_tensor(mjcf, name), rtol=1e-6, atol=0)
    assert urdf.body_mass.sum() == pytest.approx(mjcf.body_mass.sum())  # the frames add (next to) nothing


def _inertia_tensor(model: mujoco.MjModel, body: str) -> np.ndarray:
    """The body's inertia tensor in its frame (MuJoCo stores principal moments, in any order, and their axes)."""
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.body(body).iquat)
    r = rot.reshape(3, 3)
    return r @ np.diag(model.body(body).inertia) @ r.T


def _random_pose(robot: RobotSpec, rng: np.random.Generator) -> tuple[np.ndarray, tuple[float, ...],
                                                                        tuple[float, ...]]:
    """A qpos of the MJCF, with the trunk position and quaternion (x, y, z, w) /ground_truth/odom carries."""
    n_root, _ = root_size(robot)
    joints = rng.uniform(-0.8, 0.8, len(robot.joint_names))
    if robot.is_3d:
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)  # w x y z: any orientation of the floating base
        position = (rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.2, 1.0))
        q = np.r_[position, quat, joints]
        return q, position, (quat[1], quat[2], quat[3], quat[0])
    q = np.r_[rng.uniform(-1, 1), rng.uniform(0.5, 1.0), rng.uniform(-0.5, 0.5), joints]
    half = 0.5 * q[2]
    assert n_root == 3
    return q, (q[0], 0.0, q[1]), (0.0, np.sin(half), 0.0, np.cos(half))


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: Path(p).stem)
def test_tf_tree_composes_to_mujoco_body_poses(path: str) -> None:
    robot = load_robot(path)
    model = build_model(robot, parse_terrain("flat"))
    data = mujoco.MjData(model)
    tree = TfTree(robot)
    encoder = TfEncoder(tree.parents, tree.children)
    rng = np.random.default_rng(3)
    n_root, _ = root_size(robot)
    for _ in range(5):
        q, position, rotation_xyzw = _random_pose(robot, rng)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        tf = tree.transforms(dict(zip(joint_qpos_order(robot), q[n_root:], strict=True)), position, rotation_xyzw)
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
        assert sorted(world) == sorted(["world", *link_names(robot)])
        for name in body_names(robot):
            assert np.allclose(world[name][0], data.body(name).xpos, atol=1e-12), name
            assert np.allclose(world[name][1], data.body(name).xquat, atol=1e-12), name


def test_robot_description_message_decodes() -> None:
    text = build_urdf(load_robot("nusbip"))
    assert TYPES.deserialize_cdr(cdr_string_message(text), "std_msgs/msg/String").data == text

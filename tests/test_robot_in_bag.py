"""A bag of the main job, as a new user meets it: ``tfs run``, then ``tfs render bags/<latest>`` with no
GL variable set, and the robot for Foxglove / RViz (/robot_description, /tf) in the same bag."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from mujoco_bridge.bag.reader import open_messages
from mujoco_bridge.core.mjcf import build_model, joint_qpos_order
from mujoco_bridge.core.robot import JOINT_NAMES, load_robot
from mujoco_bridge.core.robot_description import body_names, link_names
from mujoco_bridge.core.terrain import parse_terrain

BIN = Path(sys.executable).parent
DURATION_S = 2.0
GL_VARIABLES = ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY", "TFS_MUJOCO_GL_CHOSEN")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``tfs run`` from a directory of its own: the bag goes to ./bags/<UTC time>_walk, as with make run."""
    cwd = tmp_path_factory.mktemp("make_run")
    r = subprocess.run([str(BIN / "tfs"), "run", "--duration", str(DURATION_S), "--timeout", "150"], cwd=cwd,
                       capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return cwd


def _latest_bag(cwd: Path) -> Path:
    bags = sorted((cwd / "bags").iterdir())
    assert bags, "tfs run wrote no bag under ./bags"
    return bags[-1]


def test_render_the_latest_bag_with_no_gl_variable_set(run_dir: Path) -> None:
    bag = _latest_bag(run_dir)
    env = {k: v for k, v in os.environ.items() if k not in GL_VARIABLES}
    r = subprocess.run([str(BIN / "tfs"), "render", f"bags/{bag.name}", "--out", "run.mp4", "--duration", "1.0"],
                       cwd=run_dir, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "31 frames" in r.stdout, r.stdout
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(run_dir / "run.mp4"))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8) for f in reader]  # decoding it is what "playable" means
    assert tuple(meta["size"]) == (640, 360) and len(frames) == 31
    assert max(float(f.std()) for f in frames) > 5.0  # a picture, not a blank frame


def _compose(tree: Any) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every frame of a TFMessage in world: position, quaternion w x y z (parents come first)."""
    world = {"world": (np.zeros(3), np.array([1.0, 0, 0, 0]))}
    for t in tree.transforms:
        p0, q0 = world[t.header.frame_id]
        tr, rot = t.transform.translation, t.transform.rotation
        v = np.zeros(3)
        mujoco.mju_rotVecQuat(v, np.array([tr.x, tr.y, tr.z]), q0)
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, q0, np.array([rot.w, rot.x, rot.y, rot.z]))
        world[t.child_frame_id] = (p0 + v, q)
    return world


def test_the_bag_holds_the_robot_description_and_a_tf_tree_per_recorded_tick(run_dir: Path) -> None:
    bag = _latest_bag(run_dir)
    robot = load_robot("nusbip")
    with next(bag.glob("*.mcap")).open("rb") as f:  # the mcap ROS 2 reader, as Foxglove reads it
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        descriptions, trees = [], []
        for _s, channel, _m, msg in reader.iter_decoded_messages(topics=["/robot_description", "/tf"]):
            (descriptions if channel.topic == "/robot_description" else trees).append(msg)
    assert len(descriptions) == 1
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    qos = {t["topic_metadata"]["name"]: t["topic_metadata"]["offered_qos_profiles"]
           for t in meta["topics_with_message_count"]}
    assert qos["/robot_description"][0]["durability"] == "transient_local"

    # MuJoCo compiles the URDF: the links and joints of the robot file's MJCF (less its planar root joints).
    urdf = mujoco.MjModel.from_xml_string(descriptions[0].data)
    mjcf = build_model(robot, parse_terrain("flat"))
    bodies = [urdf.body(i).name for i in range(1, urdf.nbody)]
    assert bodies == [mjcf.body(i).name for i in range(1, mjcf.nbody)] == list(link_names(robot))
    assert [urdf.joint(i).name for i in range(urdf.njnt)] == list(JOINT_NAMES)
    assert [mjcf.joint(i).name for i in range(mjcf.njnt)] == ["root_x", "root_z", "root_pitch", *JOINT_NAMES]
    for i in range(1, urdf.nbody):
        assert urdf.body_mass[i] == pytest.approx(mjcf.body_mass[i])

    # One tree per 10 ms of the run, every link once in each.
    assert len(trees) == round(DURATION_S / 0.01) + 1  # ticks 0 to 2 s, both ends included
    stamps = [t.transforms[0].header.stamp.sec * 10**9 + t.transforms[0].header.stamp.nanosec for t in trees]
    # One tree in each 10-ms period, at its first tick unless the recorder lost a message of it
    # (best-effort sensor topics under load); the two topics may arrive in either order.
    assert np.all(np.diff(np.asarray(stamps) // 10_000_000) == 1)
    assert np.mean(np.asarray(stamps) % 10_000_000 == 0) > 0.9
    for tree in trees:
        assert sorted(t.child_frame_id for t in tree.transforms) == sorted(link_names(robot))

    # The poses are the simulation's: composed, they are MuJoCo's body poses at the recorded qpos.
    joints = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec: m
              for *_, m in open_messages(bag, ["/joint_states"])}
    odom = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec: m
            for *_, m in open_messages(bag, ["/ground_truth/odom"])}
    data = mujoco.MjData(mjcf)
    for k in range(0, len(trees), 50):
        stamp, tree = stamps[k], trees[k]
        o, js = odom[stamp].pose.pose, joints[stamp]
        pitch = 2.0 * np.arctan2(o.orientation.y, o.orientation.w)
        data.qpos[:] = [o.position.x, o.position.z, pitch, *js.position]
        mujoco.mj_kinematics(mjcf, data)
        world = _compose(tree)
        for name in link_names(robot):
            assert np.allclose(world[name][0], data.body(name).xpos, atol=1e-9), (stamp, name)
            assert np.allclose(world[name][1], data.body(name).xquat, atol=1e-9), (stamp, name)


def test_an_in_process_walk_bag_holds_the_same_robot_topics(tmp_path: Path) -> None:
    bag = tmp_path / "walk"
    r = subprocess.run([str(BIN / "tfs"), "walk", "--duration", "1.0", "--bag", str(bag)], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    with next(bag.glob("*.mcap")).open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        topics = [c.topic for _s, c, _m, _msg in reader.iter_decoded_messages(topics=["/robot_description", "/tf"])]
    ticks = {(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec) // 10_000_000
             for *_, m in open_messages(bag, ["/joint_states"])}
    assert topics.count("/robot_description") == 1 and topics.count("/tf") == len(ticks) == 100  # 1 s at 100 Hz


def test_a_3d_walk_bag_holds_its_floating_robot(tmp_path: Path) -> None:
    """The 3D robot for Foxglove / RViz: the URDF of its twelve hinges, and /tf trees that compose to
    MuJoCo's body poses at the recorded floating-base pose and joints."""
    bag = tmp_path / "walk3d"
    r = subprocess.run([str(BIN / "tfs"), "walk", "--robot", "hoap1", "--pattern", "x_hoap", "--duration", "0.5",
                        "--bag", str(bag)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    robot = load_robot("hoap1")
    with next(bag.glob("*.mcap")).open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        descriptions, trees = [], []
        for _s, channel, _m, msg in reader.iter_decoded_messages(topics=["/robot_description", "/tf"]):
            (descriptions if channel.topic == "/robot_description" else trees).append(msg)
    assert len(descriptions) == 1
    urdf = mujoco.MjModel.from_xml_string(descriptions[0].data)
    mjcf = build_model(robot, parse_terrain("flat"))
    assert [urdf.body(i).name for i in range(1, urdf.nbody)] == list(link_names(robot))
    assert [mjcf.body(i).name for i in range(1, mjcf.nbody)] == list(body_names(robot))
    assert [urdf.joint(i).name for i in range(urdf.njnt)] == list(joint_qpos_order(robot))  # 12 hinges
    assert [mjcf.joint(i).name for i in range(mjcf.njnt)] == ["root", *joint_qpos_order(robot)]  # + floating base

    joints = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec: m
              for *_, m in open_messages(bag, ["/joint_states"])}
    odom = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec: m
            for *_, m in open_messages(bag, ["/ground_truth/odom"])}
    assert len(trees) == len({s // 10_000_000 for s in joints})  # one tree per 10 ms of the run
    data = mujoco.MjData(mjcf)
    for tree in trees[::10]:
        stamp = tree.transforms[0].header.stamp.sec * 10**9 + tree.transforms[0].header.stamp.nanosec
        o, js = odom[stamp].pose.pose, joints[stamp]
        assert len(js.name) == 12
        position = dict(zip(js.name, js.position, strict=True))
        q = o.orientation
        data.qpos[:] = [o.position.x, o.position.y, o.position.z, q.w, q.x, q.y, q.z,
                        *(position[n] for n in joint_qpos_order(robot))]
        mujoco.mj_kinematics(mjcf, data)
        world = _compose(tree)
        assert sorted(world) == sorted(["world", *link_names(robot)])
        for name in body_names(robot):
            assert np.allclose(world[name][0], data.body(name).xpos, atol=1e-9), (stamp, name)
            assert np.allclose(world[name][1], data.body(name).xquat, atol=1e-9), (stamp, name)

"""BagTf: one /tf tree per 10 ms, at the period's first tick that has both messages."""

from __future__ import annotations

from pathlib import Path

from mujoco_bridge.bag.writer import BagWriter
from mujoco_bridge.core.robot import JOINT_NAMES, load_robot
from mujoco_bridge.robot_tf import BagTf

MS = 1_000_000
ZERO = [0.0] * len(JOINT_NAMES)


def _tf(tmp_path: Path) -> tuple[BagTf, BagWriter]:
    writer = BagWriter(tmp_path / "bag")
    return BagTf(writer, load_robot("nusbip")), writer



def test_a_topic_arriving_ticks_ahead_still_gives_the_period_first_tick(tmp_path: Path) -> None:
    tf, writer = _tf(tmp_path)
    trees: list[int] = []
    # /joint_states for ticks 10..19 ms delivered before any /ground_truth/odom of them.
    for t in range(10, 20):
        assert tf.joints(t * MS, JOINT_NAMES, ZERO) == []
    for t in range(10, 20):
        if tf.base(t * MS, (0.0, 0.0, 0.8), (0.0, 0.0, 0.0, 1.0)):
            trees.append(t)
    assert trees == [10]
    assert tf.trees_written == 1
    writer.close()


def test_a_lost_message_moves_the_tree_to_the_next_complete_tick(tmp_path: Path) -> None:
    tf, writer = _tf(tmp_path)
    trees = []
    for t in range(0, 30):
        got = [] if t == 10 else tf.joints(t * MS, JOINT_NAMES, ZERO)  # tick 10's joints lost
        got += tf.base(t * MS, (0.0, 0.0, 0.8), (0.0, 0.0, 0.0, 1.0))
        if got:
            trees.append(t)
    assert trees == [0, 11, 20]
    writer.close()


def test_messages_without_a_partner_are_not_kept(tmp_path: Path) -> None:
    tf, writer = _tf(tmp_path)
    for t in range(0, 10_000):  # only /joint_states recorded: no tree, and bounded memory
        assert tf.joints(t * MS, JOINT_NAMES, ZERO) == []
    assert len(tf._joints) <= 11
    writer.close()


def test_a_3d_robot_tree_has_every_hinge_frame(tmp_path: Path) -> None:
    from rosbags.typesys import Stores, get_typestore

    from mujoco_bridge.core.robot import JOINT_NAMES_3D
    from mujoco_bridge.core.robot_description import link_names

    writer = BagWriter(tmp_path / "bag")
    robot = load_robot("hoap1")
    tf = BagTf(writer, robot)
    out = tf.joints(0, JOINT_NAMES_3D, [0.1] * 12) + tf.base(0, (0.0, 0.0, 0.25), (0.0, 0.0, 0.0, 1.0))
    assert len(out) == 2  # the description, then the first tree
    msg = get_typestore(Stores.ROS2_JAZZY).deserialize_cdr(out[1][1], "tf2_msgs/msg/TFMessage")
    assert [t.child_frame_id for t in msg.transforms] == list(link_names(robot))
    assert len(msg.transforms) == 1 + 12  # the trunk in world, then a frame per hinge
    writer.close()

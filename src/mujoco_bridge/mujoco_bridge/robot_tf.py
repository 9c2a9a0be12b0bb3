"""/robot_description and /tf in a bag: robot_state_publisher's job, done by the recorder.

A ROS tool (Foxglove, RViz) shows the robot from a URDF on /robot_description
(std_msgs/String, transient local) and its links' poses on /tf. There is no
tf2_msgs package here, so nothing can publish /tf live; both topics are
written into the bag by whoever records it (``/recorder`` in a graph,
``InprocRecorder`` in process), from the same two messages of each tick:
/joint_states (the simulation's joint positions) and /ground_truth/odom (the
simulation's trunk pose). Ground truth is fine here: /tf is for looking at,
no controller reads it. One tree per ``TF_PERIOD_NS`` of sim time (100 Hz)
keeps the cost small; /robot_description is written once, with the first tree.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from mujoco_bridge.bag.writer import BagWriter, qos_yaml
from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.core.robot_description import TfEncoder, TfTree, build_urdf, cdr_string_message
from mujoco_bridge.recorder_node import qos_to_dict

TF_TOPIC = "/tf"
ROBOT_DESCRIPTION_TOPIC = "/robot_description"
TF_PERIOD_NS = 10_000_000  # one /tf per 10 ms of sim time (the decimation the issue allows)
JOINT_STATES_TOPIC = "/joint_states"
ODOM_TOPIC = "/ground_truth/odom"
# As robot_state_publisher offers them: the description latched, /tf reliable with tf2's depth.
DESCRIPTION_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
TF_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)

_STAMP = struct.Struct("<iI")


def header_stamp_ns(cdr: bytes | memoryview) -> int:
    """header.stamp of a CDR message that starts with a std_msgs/Header (JointState, Odometry)."""
    sec, nanosec = _STAMP.unpack_from(cdr, 4)  # after the 4-byte encapsulation header
    return int(sec) * 1_000_000_000 + int(nanosec)


class BagTf:
    """Adds /robot_description and /tf to ``writer``; ``joints``/``base`` return the records to write."""

    def __init__(self, writer: BagWriter, robot: RobotSpec, period_ns: int = TF_PERIOD_NS) -> None:
        self.tree = TfTree(robot)
        self.encoder = TfEncoder(self.tree.parents, self.tree.children)
        self.period_ns = int(period_ns)
        self._description = cdr_string_message(build_urdf(robot))
        self._h_description = writer.add_topic(ROBOT_DESCRIPTION_TOPIC, "std_msgs/msg/String",
                                               qos_yaml([qos_to_dict(DESCRIPTION_QOS)]))
        self._h_tf = writer.add_topic(TF_TOPIC, "tf2_msgs/msg/TFMessage", qos_yaml([qos_to_dict(TF_QOS)]))
        self._described = False
        self._last_period = -1
        # By stamp: under load one topic's messages can arrive several ticks ahead of the
        # other's, and the tree must be the period's first tick that has both.
        self._joints: dict[int, dict[str, float]] = {}
        self._base: dict[int, tuple[tuple[float, ...], tuple[float, ...]]] = {}
        self.trees_written = 0

    def due(self, stamp_ns: int) -> bool:
        """Whether a tree at ``stamp_ns`` would be written (the first tick of a period not yet covered)."""
        return stamp_ns // self.period_ns > self._last_period

    def joints(self, stamp_ns: int, names: Sequence[str], positions: Sequence[float]) -> list[tuple[int, bytes]]:
        if not self.due(stamp_ns):
            return []
        self._joints[stamp_ns] = dict(zip(names, (float(p) for p in positions), strict=True))
        self._forget_before(stamp_ns - self.period_ns, self._joints)
        return self._tree(stamp_ns)

    def base(self, stamp_ns: int, position_m: Sequence[float], rotation_xyzw: Sequence[float]) \
            -> list[tuple[int, bytes]]:
        if not self.due(stamp_ns):
            return []
        self._base[stamp_ns] = (tuple(position_m), tuple(rotation_xyzw))
        self._forget_before(stamp_ns - self.period_ns, self._base)
        return self._tree(stamp_ns)

    def trees(self, stamps_ns: NDArray[np.int64], names: Sequence[str], joint_position_rad: NDArray[np.float64],
              trunk_position_m: NDArray[np.float64], trunk_rotation_xyzw: NDArray[np.float64]) \
            -> dict[int, list[tuple[int, bytes]]]:
        """The records ``joints`` then ``base`` would give at each of these ticks (increasing
        stamps, one row each; joints (m, len(names))), by row: a whole block's trees at once."""
        periods = stamps_ns // self.period_ns
        first = np.flatnonzero(np.diff(periods, prepend=self._last_period))
        rows = [int(r) for r in first if periods[r] > self._last_period]
        if not rows:
            return {}
        order = [list(names).index(j.name) for j in self.tree.joints]
        t, q = self.tree.transforms_block(joint_position_rad[rows][:, order], trunk_position_m[rows],
                                          trunk_rotation_xyzw[rows])
        encoded = self.encoder.encode_block(stamps_ns[rows], t, q)
        self._last_period = int(periods[rows[-1]])
        self.trees_written += len(rows)
        out = {r: [(self._h_tf, data)] for r, data in zip(rows, encoded, strict=True)}
        if not self._described:
            self._described = True
            out[rows[0]].insert(0, (self._h_description, self._description))
        return out

    @staticmethod
    def _forget_before(stamp_ns: int, pending: dict[int, Any]) -> None:
        """Bounds what waits for its partner (a topic not recorded at all never sends one)."""
        for s in [s for s in pending if s < stamp_ns]:
            del pending[s]

    def _tree(self, stamp: int) -> list[tuple[int, bytes]]:
        """The tree once both messages of one tick are in (they arrive in either order)."""
        if stamp not in self._joints or stamp not in self._base:
            return []
        position, rotation = self._base[stamp]
        tf = self.tree.transforms(self._joints[stamp], position, rotation)
        self._last_period = stamp // self.period_ns  # what waits of this period: forgotten on the next inserts
        out = []
        if not self._described:
            self._described = True
            out.append((self._h_description, self._description))
        out.append((self._h_tf, self.encoder.encode(stamp, tf)))
        self.trees_written += 1
        return out

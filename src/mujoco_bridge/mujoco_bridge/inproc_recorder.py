"""Recording an in-process run into the same bag layout as a graph run.

The messages are the bridge's own (StateMessages), serialized with rclpy's
CDR serializer, so analysis cannot tell an in-process bag from a graph one.
No DDS is involved: nothing here creates a node.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from types import TracebackType
from typing import Any, Self

from rclpy.serialization import serialize_message

from mujoco_bridge.bag.writer import BagWriter, qos_yaml
from mujoco_bridge.cdr_template import CdrTemplate
from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.recorder_node import qos_to_dict
from mujoco_bridge.robot_tf import JOINT_STATES_TOPIC, ODOM_TOPIC, BagTf
from mujoco_bridge.state_msgs import GROUND_TRUTH_TOPICS, JOINT_COMMANDS, REFERENCE, STATE_TOPICS, Topic


class InprocRecorder:
    def __init__(self, bag_dir: Path, extra_topics: tuple[Topic, ...] = (), flush_period_ns: int = 500_000_000,
                 robot: RobotSpec | None = None):
        """``robot``: also write /robot_description and /tf (``mujoco_bridge.robot_tf``), as /recorder does."""
        self.bag_dir = Path(bag_dir)
        self.writer = BagWriter(self.bag_dir, flush_period_ns)
        self.tf = None if robot is None else BagTf(self.writer, robot)
        self._handle: dict[str, int] = {}
        self._exact_len: dict[tuple[str, int], int] = {}
        self._templates: dict[str, CdrTemplate] = {}
        self._pending: list[tuple[int, bytes]] = []
        self._pending_stamp = -1
        for topic in (*STATE_TOPICS, *GROUND_TRUTH_TOPICS, JOINT_COMMANDS, REFERENCE, *extra_topics):
            self.add_topic(topic)

    def add_topic(self, topic: Topic) -> None:
        if topic.name not in self._handle:
            qos = qos_yaml([qos_to_dict(topic.qos)])
            self._handle[topic.name] = self.writer.add_topic(topic.name, topic.type_name, qos)

    def handle(self, topic: Topic) -> int:
        """The writer's handle of a topic added here."""
        return self._handle[topic.name]

    def record(self, topic: Topic, msg: Any, stamp_ns: int) -> None:
        """Queue ``msg`` for log time ``stamp_ns``; a tick's messages are written together."""
        if stamp_ns != self._pending_stamp:
            self.write_pending()
            self._pending_stamp = stamp_ns
        template = self._templates.get(topic.name)
        data = None if template is None else template.encode(msg)
        if data is None:
            data = self._serialize(topic, msg)
        self._pending.append((self._handle[topic.name], data))
        if self.tf is not None and self.tf.due(stamp_ns):
            if topic.name == JOINT_STATES_TOPIC:
                self._pending += self.tf.joints(stamp_ns, msg.name, msg.position)
            elif topic.name == ODOM_TOPIC:
                p, q = msg.pose.pose.position, msg.pose.pose.orientation
                self._pending += self.tf.base(stamp_ns, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w))

    def record_raw(self, stamp_ns: int, payloads: list[tuple[Topic, bytes]]) -> None:
        """Queue payloads already in CDR (mujoco_bridge.state_cdr) for log time ``stamp_ns``."""
        if stamp_ns != self._pending_stamp:
            self.write_pending()
            self._pending_stamp = stamp_ns
        handle = self._handle
        self._pending += [(handle[topic.name], data) for topic, data in payloads]

    def record_tf_joints(self, stamp_ns: int, names: Sequence[str], positions: Sequence[float]) -> None:
        """/tf of the legs, when due (as ``record`` does on /joint_states)."""
        if self.tf is not None and self.tf.due(stamp_ns):
            self._pending += self.tf.joints(stamp_ns, names, positions)

    def record_tf_base(self, stamp_ns: int, position_m: Sequence[float], rotation_xyzw: Sequence[float]) -> None:
        """/tf of the trunk, when due (as ``record`` does on the ground-truth odometry)."""
        if self.tf is not None and self.tf.due(stamp_ns):
            self._pending += self.tf.base(stamp_ns, position_m, rotation_xyzw)

    def write_pending(self) -> None:
        """Write what ``record``/``record_raw`` queued (also before writing to the bag by another way)."""
        if self._pending:
            self.writer.write_batch(self._pending_stamp, self._pending)
            self._pending = []

    def _serialize(self, topic: Topic, msg: Any) -> bytes:
        """The slow, general way (rclpy), which also makes the topic's template for next time."""
        raw = serialize_message(msg)
        exact = self._exact_len.get((topic.name, len(raw)))
        if exact is None:
            exact = self._learn_exact_len(topic, raw)
        data = raw[:exact]
        if CdrTemplate.supports(topic.type_name):
            self._templates[topic.name] = CdrTemplate(topic.type_name, msg, data)
        return data

    def _learn_exact_len(self, topic: Topic, raw: bytes) -> int:
        """rclpy's serialize_message returns a few bytes of slack after a message with an
        empty float64[] (the buffer's size estimate, not the data), which strict CDR readers
        such as rosbags refuse; DDS delivers the exact size. A topic's messages keep their
        shape (names and array lengths), so the exact size found once per raw size holds."""
        typestore = self.writer.typestore
        for cut in range(0, 9):
            try:
                typestore.deserialize_cdr(raw[: len(raw) - cut], topic.type_name)
            except Exception:  # any decode failure means: not this length
                continue
            self._exact_len[(topic.name, len(raw))] = len(raw) - cut
            return len(raw) - cut
        raise ValueError(f"{topic.name}: cannot find the CDR size of a {topic.type_name}")

    def close(self) -> None:
        self.write_pending()
        self.writer.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

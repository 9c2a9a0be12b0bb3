"""Recording an in-process run into the same bag layout as a graph run.

The messages are the bridge's own (StateMessages), serialized with rclpy's
CDR serializer, so analysis cannot tell an in-process bag from a graph one.
No DDS is involved: nothing here creates a node.
"""

from __future__ import annotations

from pathlib import Path
from types import TracebackType
from typing import Any, Self

from rclpy.serialization import serialize_message

from mujoco_bridge.bag.writer import BagWriter, qos_yaml
from mujoco_bridge.recorder_node import qos_to_dict
from mujoco_bridge.state_msgs import GROUND_TRUTH_TOPICS, JOINT_COMMANDS, STATE_TOPICS, Topic


class InprocRecorder:
    def __init__(self, bag_dir: Path, extra_topics: tuple[Topic, ...] = (), flush_period_ns: int = 500_000_000):
        self.bag_dir = Path(bag_dir)
        self.writer = BagWriter(self.bag_dir, flush_period_ns)
        self._handle: dict[str, int] = {}
        self._exact_len: dict[tuple[str, int], int] = {}
        for topic in (*STATE_TOPICS, *GROUND_TRUTH_TOPICS, JOINT_COMMANDS, *extra_topics):
            self.add_topic(topic)

    def add_topic(self, topic: Topic) -> None:
        if topic.name not in self._handle:
            qos = qos_yaml([qos_to_dict(topic.qos)])
            self._handle[topic.name] = self.writer.add_topic(topic.name, topic.type_name, qos)

    def record(self, topic: Topic, msg: Any, stamp_ns: int) -> None:
        raw = serialize_message(msg)
        exact = self._exact_len.get((topic.name, len(raw)))
        if exact is None:
            exact = self._learn_exact_len(topic, raw)
        self.writer.write_raw(self._handle[topic.name], stamp_ns, raw[:exact])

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
        self.writer.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

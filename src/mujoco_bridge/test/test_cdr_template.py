"""In-process recording encodes exactly what rclpy would, and bags read back whole."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rclpy.serialization import serialize_message
from rosbags.typesys import Stores, get_typestore

from mujoco_bridge.bag.reader import open_messages
from mujoco_bridge.cdr_template import CdrTemplate
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.sim import BipedSim
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.inproc_recorder import InprocRecorder
from mujoco_bridge.state_msgs import StateMessages

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def _same(a: object, b: object) -> bool:
    if hasattr(a, "__dataclass_fields__"):
        return all(_same(getattr(a, f), getattr(b, f)) for f in a.__dataclass_fields__)  # type: ignore[attr-defined]
    if isinstance(a, np.ndarray):
        return bool(np.array_equal(a, b))
    if isinstance(a, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))  # type: ignore[arg-type]
    return a == b


def test_template_encoding_decodes_to_the_same_message_as_rclpy() -> None:
    sim = BipedSim(load_robot("nusbip"), parse_terrain("flat"))
    msgs = StateMessages(sim)
    templates: dict[str, CdrTemplate] = {}
    rng = np.random.default_rng(0)
    for tick in range(30):
        for topic, msg in (*msgs.state(), *msgs.ground_truth()):
            if topic.name not in templates:
                raw = serialize_message(msg)
                templates[topic.name] = CdrTemplate(topic.type_name, msg, raw)
                continue
            fast = templates[topic.name].encode(msg)
            assert fast is not None, topic.name
            expected = TYPESTORE.deserialize_cdr(serialize_message(msg)[: len(fast)], topic.type_name)
            assert _same(TYPESTORE.deserialize_cdr(fast, topic.type_name), expected), (topic.name, tick)
        sim.step(rng.uniform(-30, 30, 6))


def test_a_message_of_another_shape_is_refused_by_the_template() -> None:
    sim = BipedSim(load_robot("nusbip"), parse_terrain("flat"))
    msgs = StateMessages(sim)
    topic, joints = list(msgs.state())[-1]
    template = CdrTemplate(topic.type_name, joints, serialize_message(joints))
    joints.name = joints.name[:-1]
    assert template.encode(joints) is None


def test_inproc_bag_holds_every_message_readable_by_rosbags(tmp_path: Path) -> None:
    sim = BipedSim(load_robot("nusbip"), parse_terrain("flat"))
    msgs = StateMessages(sim)
    with InprocRecorder(tmp_path / "bag") as rec:
        for _ in range(50):
            for topic, msg in (*msgs.state(), *msgs.ground_truth()):
                rec.record(topic, msg, sim.clock_ns)
            sim.step(np.zeros(6))
    stamps = [m.header.stamp.nanosec for *_, m in open_messages(tmp_path / "bag", ["/foot_contacts"])]
    assert stamps == [k * 1_000_000 for k in range(50)]
    assert sum(1 for _ in open_messages(tmp_path / "bag", ["/ground_truth/odom"])) == 50

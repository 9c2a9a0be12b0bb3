"""The payloads written straight from the simulation decode to the message path's messages, tick by
tick, and have its exact size (rclpy leaves its alignment padding uninitialised, so the bytes there
may differ; no reader looks at them)."""

from __future__ import annotations

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from mujoco_bridge.analysis.series import payload_layout
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.sim import BipedSim
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.state_cdr import JointStateCdr, StateCdr
from mujoco_bridge.state_msgs import StateMessages


def _exact(topic_type: str, msg: object) -> bytes:
    raw = serialize_message(msg)
    return bytes(raw[: payload_layout(raw, topic_type).length])


@pytest.mark.parametrize("robot", ["nusbip", "hoap1"])
def test_state_and_ground_truth_bytes_equal_the_message_path(robot: str) -> None:
    sim = BipedSim(load_robot(robot), parse_terrain("flat"))
    msgs, cdr = StateMessages(sim), StateCdr(sim)
    rng = np.random.default_rng(0)
    for _ in range(30):
        sim.step(rng.normal(0.0, 0.5, len(sim.joint_names)))
        stamp = sim.clock_ns
        fast = [*cdr.state(stamp, sim.sense()), *cdr.ground_truth(stamp, sim.ground_truth())]
        slow = [*msgs.state(), *msgs.ground_truth()]
        assert [t.name for t, _ in fast] == [t.name for t, _ in slow]
        for (topic, data), (_, msg) in zip(fast, slow, strict=True):
            assert len(data) == len(_exact(topic.type_name, msg)), topic.name
            assert deserialize_message(data, topic.msg_type) == msg, topic.name


def test_a_joint_state_of_fixed_fields_encodes_as_rclpy_does() -> None:
    from sensor_msgs.msg import JointState

    names = ["a", "b", "c"]
    enc = JointStateCdr(names, ("position", "velocity"))
    msg = JointState(name=names, position=[1.0, 2.0, 3.0], velocity=[-1.0, 0.5, 0.25])
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345
    data = enc.encode(12_000_000_345, [1.0, 2.0, 3.0], [-1.0, 0.5, 0.25])
    assert len(data) == len(_exact("sensor_msgs/msg/JointState", msg))
    assert deserialize_message(data, JointState) == msg

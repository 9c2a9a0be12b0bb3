"""LearnedLayout: payloads shaped like a learned one are read in place; any other shape is refused."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Imu, JointState

from mujoco_bridge.cdr_reader import LearnedLayout
from mujoco_bridge.state_msgs import to_time

NAMES = ["left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle"]
finite = st.floats(-1e6, 1e6)


def joints(stamp_ns: int, q: list[float], qd: list[float], names: list[str] | None = None) -> bytes:
    msg = JointState(name=list(NAMES if names is None else names), position=q, velocity=qd)
    msg.header.stamp = to_time(stamp_ns)
    return bytes(serialize_message(msg))


def layout() -> LearnedLayout:
    reader = LearnedLayout("sensor_msgs/msg/JointState", ("position", "velocity"))
    reader.learn(joints(5, [0.0] * 6, [0.0] * 6))
    return reader


@given(stamp=st.integers(0, (2**31 - 1) * 10**9),  # builtin_interfaces/Time: int32 seconds
       q=st.lists(finite, min_size=6, max_size=6),
       qd=st.lists(finite, min_size=6, max_size=6))
def test_a_payload_of_the_learned_shape_reads_back_its_stamp_and_values(stamp: int, q: list[float],
                                                                      qd: list[float]) -> None:
    got = layout().read(joints(stamp, q, qd))
    assert got is not None
    assert got[0] == stamp
    assert np.array_equal(got[1][0], q) and np.array_equal(got[1][1], qd)


def test_other_names_counts_or_types_are_refused() -> None:
    reader = layout()
    assert reader.read(joints(5, [0.0] * 6, [0.0] * 6, names=NAMES[::-1])) is None  # same length, other names
    assert reader.read(joints(5, [0.0] * 5, [0.0] * 5, names=NAMES[:5])) is None
    assert reader.read(joints(5, [0.0] * 6, [0.0] * 5)) is None
    assert reader.read(bytes(serialize_message(Imu()))) is None
    assert not LearnedLayout("sensor_msgs/msg/JointState", ("position",)).learned


def test_nothing_is_read_before_a_payload_is_learned() -> None:
    reader = LearnedLayout("sensor_msgs/msg/JointState", ("position",))
    assert reader.read(joints(5, [0.0] * 6, [0.0] * 6)) is None

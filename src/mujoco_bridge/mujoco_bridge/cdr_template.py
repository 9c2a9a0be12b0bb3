"""Fast CDR encoding of fixed-shape messages, for in-process recording.

The bridge's messages keep their shape from tick to tick (the same joint
names, frame ids and array lengths); only the stamp and the float64 fields
change. So one message is serialized by rclpy, its field offsets are found
with the analysis tool's CDR walker, and later messages are that payload with
the stamp and floats written over it: about 10x cheaper than
``rclpy.serialization.serialize_message``, and the exact payload size (rclpy's
leaves slack after an empty float64[], which strict readers refuse). A message
of another shape is reported, and the caller serializes it the slow way.
"""

from __future__ import annotations

import array
import struct
from collections.abc import Callable
from typing import Any

import numpy as np

from mujoco_bridge.analysis.series import LAYOUTS, payload_layout

_STAMP = struct.Struct("<iI")


def _xyz(v: Any) -> tuple[float, float, float]:
    return (v.x, v.y, v.z)


def _xyzw(q: Any) -> tuple[float, float, float, float]:
    return (q.x, q.y, q.z, q.w)


# Per message type: how to read each float64 field of LAYOUTS from an rclpy message.
Getter = Callable[[Any], Any]
GETTERS: dict[str, dict[str, Getter]] = {
    "rosgraph_msgs/msg/Clock": {},
    "sensor_msgs/msg/JointState": {
        "position": lambda m: m.position, "velocity": lambda m: m.velocity, "effort": lambda m: m.effort,
    },
    "sensor_msgs/msg/Imu": {
        "orientation": lambda m: _xyzw(m.orientation),
        "orientation_covariance": lambda m: m.orientation_covariance,
        "angular_velocity": lambda m: _xyz(m.angular_velocity),
        "angular_velocity_covariance": lambda m: m.angular_velocity_covariance,
        "linear_acceleration": lambda m: _xyz(m.linear_acceleration),
        "linear_acceleration_covariance": lambda m: m.linear_acceleration_covariance,
    },
    "geometry_msgs/msg/WrenchStamped": {
        "force": lambda m: _xyz(m.wrench.force), "torque": lambda m: _xyz(m.wrench.torque),
    },
    "geometry_msgs/msg/PointStamped": {"point": lambda m: _xyz(m.point)},
    "nav_msgs/msg/Odometry": {
        "position": lambda m: _xyz(m.pose.pose.position),
        "orientation": lambda m: _xyzw(m.pose.pose.orientation),
        "pose_covariance": lambda m: m.pose.covariance,
        "linear": lambda m: _xyz(m.twist.twist.linear),
        "angular": lambda m: _xyz(m.twist.twist.angular),
        "twist_covariance": lambda m: m.twist.covariance,
    },
}


def _shape(msg: Any) -> tuple[Any, ...]:
    """What must not change for a template to hold: strings and array lengths."""
    header = getattr(msg, "header", None)
    parts: list[Any] = [None if header is None else header.frame_id]
    if hasattr(msg, "name"):
        parts += [tuple(msg.name), len(msg.position), len(msg.velocity), len(msg.effort)]
    if hasattr(msg, "child_frame_id"):
        parts.append(msg.child_frame_id)
    return tuple(parts)


class CdrTemplate:
    """Encoder for one topic's messages, made from a serialized example of the same shape."""

    def __init__(self, msgtype: str, example_msg: Any, example_cdr: bytes) -> None:
        layout = payload_layout(example_cdr, msgtype)
        self.template = bytes(example_cdr[: layout.length])
        self.stamp_offset = layout.stamp
        self.fields = [
            (GETTERS[msgtype][name], off, struct.Struct(f"<{count}d")) for name, (off, count) in layout.offsets.items()
        ]
        self.shape = _shape(example_msg)
        self._is_clock = msgtype == "rosgraph_msgs/msg/Clock"

    @staticmethod
    def supports(msgtype: str) -> bool:
        return msgtype in GETTERS and msgtype in LAYOUTS

    def encode(self, msg: Any) -> bytes | None:
        """The CDR payload of ``msg``, or None if its shape differs from the template's."""
        if _shape(msg) != self.shape:
            return None
        buf = bytearray(self.template)
        stamp = msg.clock if self._is_clock else msg.header.stamp
        _STAMP.pack_into(buf, self.stamp_offset, stamp.sec, stamp.nanosec)
        for get, off, packer in self.fields:
            values = get(msg)
            if isinstance(values, array.array | np.ndarray):
                buf[off : off + 8 * len(values)] = values.tobytes()  # float64 already, native = LE here
            else:
                packer.pack_into(buf, off, *values)
        return bytes(buf)

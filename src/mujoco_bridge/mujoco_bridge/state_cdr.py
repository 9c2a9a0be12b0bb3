"""The bridge's per-tick messages as CDR bytes, written straight from the simulation's arrays.

``StateMessages`` fills rclpy message objects, which then cost a serialization each (even the
template one of cdr_template: it reads every field back out of the object). Here each topic's
payload is made once by rclpy from ``StateMessages`` itself (so the layout, names and frame
ids are exactly the bridge's), its stamp and float64 offsets found with the analysis walker,
and every later tick writes the stamp and the arrays into a copy of it: the same bytes, no
message object. ``test_state_cdr.py`` checks the bytes equal the message path's, tick by tick.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from rclpy.serialization import serialize_message

from mujoco_bridge.analysis.series import payload_layout
from mujoco_bridge.core.robot import FEET
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N, BipedSim, GroundTruth, SensorReading
from mujoco_bridge.state_msgs import (
    ANKLE_FT,
    CLOCK,
    COM,
    FOOT_CONTACTS,
    FOOT_WRENCH,
    IMU,
    JOINT_STATES,
    ODOM,
    PUSH,
    StateMessages,
    Topic,
)

_STAMP = struct.Struct("<iI")
Fill = Callable[[Any], Any]  # the values of one float64 field (array-like), from a reading or truth


class PayloadTemplate:
    """One topic's payload: a template and where its stamp and float64 fields go."""

    def __init__(self, msgtype: str, example_cdr: bytes, fields: dict[str, Fill]) -> None:
        layout = payload_layout(example_cdr, msgtype)
        # Padding zeroed: rclpy leaves it uninitialised, and a bag's bytes should not depend on
        # which process made the template (everything but the header, stamp, lengths and strings,
        # and the float64 fields is padding).
        keep = layout.structure[: layout.length].copy()
        keep[:4] = True
        keep[layout.stamp : layout.stamp + 8] = True
        for offset, count in layout.offsets.values():  # covariances and other fields not filled stay
            keep[offset : offset + 8 * count] = True
        template = np.frombuffer(bytes(example_cdr[: layout.length]), np.uint8).copy()
        template[~keep] = 0
        self.template = template.tobytes()
        self.stamp_offset = layout.stamp
        # (name, byte offset, float count, fill) of each field: what a block encoder writes (block_recorder).
        self.field_layout = [(name, *layout.offsets[name], fill) for name, fill in fields.items()]
        # One buffer reused: float64 views into it at each field (numpy writes them in place).
        self._buf = bytearray(self.template)
        self.fields = [(np.frombuffer(self._buf, "<f8", layout.offsets[name][1], layout.offsets[name][0]), fill)
                       for name, fill in fields.items()]

    def encode(self, stamp_ns: int, source: Any) -> bytes:
        """The payload with this stamp and the fields' values from ``source`` (ValueError: a
        field of another length)."""
        buf = self._buf
        _STAMP.pack_into(buf, self.stamp_offset, stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)
        for view, fill in self.fields:
            view[...] = fill(source)
        return bytes(buf)


# The fills index the last axes only, so they serve one tick or a block of ticks alike
# (a leading tick axis, block_recorder).
def _odom_orientation(g: GroundTruth) -> NDArray[np.float64]:
    return g.trunk_quat_wxyz[..., [1, 2, 3, 0]]  # w, x, y, z -> x, y, z, w


class StateCdr:
    """``state()`` and ``ground_truth()`` of StateMessages, as (topic, CDR bytes) per tick."""

    def __init__(self, sim: BipedSim) -> None:
        self.sim = sim
        msgs = StateMessages(sim)
        examples = {topic.name: (topic, msg) for topic, msg in (*msgs.state(), *msgs.ground_truth())}
        sense: dict[str, dict[str, Fill]] = {
            CLOCK.name: {},
            IMU.name: {"orientation": lambda s: s.imu_orientation_xyzw,
                       "angular_velocity": lambda s: s.imu_angular_velocity_rad_s,
                       "linear_acceleration": lambda s: s.imu_linear_acceleration_m_s2},
            FOOT_CONTACTS.name: {"position": lambda s: s.contact_normal_force_n > CONTACT_THRESHOLD_N,
                                 "effort": lambda s: s.contact_normal_force_n},
            **{ANKLE_FT[f].name: {"force": _ankle(i, "force"), "torque": _ankle(i, "torque")}
               for i, f in enumerate(FEET)},
            JOINT_STATES.name: {"position": lambda s: s.joint_position_rad,
                                "velocity": lambda s: s.joint_velocity_rad_s,
                                "effort": lambda s: s.joint_effort_nm},
        }
        truth: dict[str, dict[str, Fill]] = {
            **{FOOT_WRENCH[f].name: {"force": _wrench(f, "force"), "torque": _wrench(f, "torque")} for f in FEET},
            ODOM.name: {"position": lambda g: g.trunk_position_m, "orientation": _odom_orientation,
                        "linear": lambda g: g.trunk_linear_velocity_m_s,
                        "angular": lambda g: g.trunk_angular_velocity_rad_s},
            COM.name: {"point": lambda g: g.com_position_m},
            PUSH.name: {"force": lambda g: (g.push_force_n, 0.0, 0.0)},
        }
        # The order of StateMessages.state() / ground_truth(): the bridge's publication order.
        self.state_templates = [self._template(examples[t.name], sense[t.name]) for t, _ in msgs.state()]
        self.truth_templates = [self._template(examples[t.name], truth[t.name]) for t, _ in msgs.ground_truth()]

    @staticmethod
    def _template(example: tuple[Topic, Any], fields: dict[str, Fill]) -> tuple[Topic, PayloadTemplate]:
        topic, msg = example
        return topic, PayloadTemplate(topic.type_name, serialize_message(msg), fields)

    def state(self, stamp_ns: int, reading: SensorReading) -> list[tuple[Topic, bytes]]:
        """The sensed state of a tick (``reading`` = ``sim.sense()`` then)."""
        return [(topic, t.encode(stamp_ns, reading)) for topic, t in self.state_templates]

    def ground_truth(self, stamp_ns: int, truth: GroundTruth) -> list[tuple[Topic, bytes]]:
        """The analysis-only messages of a tick (``truth`` = ``sim.ground_truth()`` then)."""
        return [(topic, t.encode(stamp_ns, truth)) for topic, t in self.truth_templates]


def _ankle(i: int, what: str) -> Fill:
    return (lambda s: s.ankle_force_n[..., i, :]) if what == "force" else (lambda s: s.ankle_torque_nm[..., i, :])


def _wrench(foot: str, what: str) -> Fill:
    return (lambda g: g.foot_force_n[foot]) if what == "force" else (lambda g: g.foot_torque_nm[foot])


class JointStateCdr:
    """A JointState of fixed names and fields (the controller's command and reference) as CDR."""

    def __init__(self, names: Sequence[str], fields: Sequence[str]) -> None:
        from sensor_msgs.msg import JointState

        n = len(names)
        msg = JointState(name=list(names))
        for f in fields:
            setattr(msg, f, [0.0] * n)
        self.fields = tuple(fields)
        fills: dict[str, Fill] = {f: _item(k) for k, f in enumerate(fields)}
        self.template = PayloadTemplate("sensor_msgs/msg/JointState", serialize_message(msg), fills)

    def encode(self, stamp_ns: int, *values: Any) -> bytes:
        """``values`` in ``fields`` order, each one float per joint."""
        return self.template.encode(stamp_ns, values)


def _item(k: int) -> Fill:
    return lambda values: values[k]

"""Malformed messages on every topic /tfs_controller and /tfs_supervisor subscribe to (issue 16).

Hypothesis writes the message contents; each message is serialized to CDR and
read back (what the subscription hands the callback) and fed to the node's own
callback, in-process. Real ticks interleaved with malformed messages (wrong
joint names or counts, unequal lengths, empty arrays, NaN, no rotation, stamps
in the past and the future) must each be answered with exactly one finite
command; every malformed message is dropped and counted on /diagnostics.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
import rclpy
from fuzz_support import FUZZ, hostile_floats
from hypothesis import given
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64, Float64MultiArray

from mujoco_bridge.core.robot import CONTACT_POINTS, JOINT_NAMES
from mujoco_bridge.state_msgs import stamp_ns, to_time
from tfs_controller import gait_event_msg
from tfs_controller.controller_node import ControllerNode
from tfs_controller.core.supervisor import GaitEvent
from tfs_controller.core.tick_sync import MAX_AHEAD_NS
from tfs_controller.supervisor_node import SupervisorNode
from tfs_pattern_gen.core.pattern_file import load_pattern
from tfs_pattern_gen.core.pattern_msg import FIELDS, pattern_to_array

TICK_NS = 1_000_000
STANDING_Q = np.array([-0.2, 0.4, -0.2, 0.1, 0.2, -0.3])


class Published:
    """Stands in for a publisher: keeps (stamp, efforts) of what the node sends."""

    def __init__(self) -> None:
        self.sent: list[tuple[int, np.ndarray]] = []

    def publish(self, msg: JointState | bytes) -> None:
        if isinstance(msg, bytes):  # the controller publishes its command pre-serialized
            msg = deserialize_message(msg, JointState)
        self.sent.append((stamp_ns(msg.header.stamp), np.array(msg.effort)))


def wire(msg: Any) -> Any:
    """Through CDR and back, as a subscription delivers it."""
    return deserialize_message(serialize_message(msg), type(msg))


@pytest.fixture(scope="module")
def nodes() -> Iterator[dict[str, Any]]:
    rclpy.init(args=["--ros-args", "-p", "mode:=walk"])
    controller, supervisor = ControllerNode(), SupervisorNode()
    controller.pub_cmd = Published()  # type: ignore[assignment]
    pattern = Float64MultiArray(data=pattern_to_array(load_pattern("x_sym").pattern))
    controller._on_pattern(wire(pattern))
    try:
        yield {"controller": controller, "supervisor": supervisor, "clock": [10_000_000_000]}
    finally:
        controller.destroy_node()
        supervisor.destroy_node()
        rclpy.try_shutdown()


# --- messages -----------------------------------------------------------------------------------

def joints_msg(stamp: int, names: list[str] | None = None, q: Any = None, qd: Any = None) -> JointState:
    msg = JointState(name=list(JOINT_NAMES) if names is None else names)
    msg.header.stamp = to_time(stamp)
    msg.position = list(STANDING_Q if q is None else q)
    msg.velocity = [0.0] * 6 if qd is None else list(qd)
    return msg


def imu_msg(stamp: int, quat: tuple[float, ...] = (0.0, 0.0, 0.0, 1.0), gyro: tuple[float, ...] = (0.0,) * 3) -> Imu:
    msg = Imu()
    msg.header.stamp = to_time(stamp)
    o, w = msg.orientation, msg.angular_velocity
    o.x, o.y, o.z, o.w = quat
    w.x, w.y, w.z = gyro
    return msg


def contacts_msg(stamp: int, names: list[str] | None = None, switches: Any = None) -> JointState:
    msg = JointState(name=list(CONTACT_POINTS) if names is None else names)
    msg.header.stamp = to_time(stamp)
    msg.position = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0] if switches is None else list(switches)
    return msg


def floats_n(n: int) -> st.SearchStrategy[list[float]]:
    return st.lists(hostile_floats, min_size=n, max_size=n).filter(lambda v: not math.isfinite(sum(v)))


wrong_names = st.one_of(
    st.just([]),
    st.permutations(list(JOINT_NAMES)).filter(lambda p: tuple(p) != JOINT_NAMES),
    st.lists(st.sampled_from([*JOINT_NAMES, "neck", ""]), max_size=8).filter(lambda p: tuple(p) != JOINT_NAMES),
)


@st.composite
def malformed(draw: st.DrawFn, stamp: int) -> tuple[str, Any]:
    """One malformed sensor message, stamped for the tick in progress."""
    what = draw(st.sampled_from(["names", "length", "nan_q", "nan_qd", "empty", "imu_nan", "imu_rot",
                                 "contact_names", "contact_length", "contact_nan"]))
    if what == "names":
        names = draw(wrong_names)
        return "joints", joints_msg(stamp, names, [0.0] * len(names), [0.0] * len(names))
    if what == "length":
        n = draw(st.sampled_from([0, 1, 5, 7, 100]))
        return "joints", joints_msg(stamp, q=[0.1] * n) if draw(st.booleans()) else joints_msg(stamp, qd=[0.1] * n)
    if what == "nan_q":
        return "joints", joints_msg(stamp, q=draw(floats_n(6)))
    if what == "nan_qd":
        return "joints", joints_msg(stamp, qd=draw(floats_n(6)))
    if what == "empty":
        return "joints", joints_msg(stamp, [], [], [])
    if what == "imu_nan":
        return "imu", imu_msg(stamp, tuple(draw(floats_n(4))))
    if what == "imu_rot":
        k = draw(st.sampled_from([0.0, 0.5, 2.0, 1e6]))
        return "imu", imu_msg(stamp, (0.0, 0.0, 0.0, k), tuple(draw(st.lists(hostile_floats, min_size=3,
                                                                               max_size=3))))
    if what == "contact_names":
        return "contacts", contacts_msg(stamp, draw(st.lists(st.text(max_size=5), max_size=9)
                                                    .filter(lambda p: tuple(p) != CONTACT_POINTS)), [])
    if what == "contact_length":
        return "contacts", contacts_msg(stamp, switches=[1.0] * draw(st.sampled_from([0, 4, 9])))
    return "contacts", contacts_msg(stamp, switches=draw(floats_n(8)))


@st.composite
def a_run(draw: st.DrawFn) -> list[tuple[str, Any, str]]:
    """Ticks (their three parts in any order) with malformed and mis-stamped messages in between.

    Each item: (kind, message, what it is: "tick" part, "bad" content, "past", "future", "stray").
    """
    items: list[tuple[str, Any, str]] = []
    for k in range(draw(st.integers(1, 6))):
        stamp = (k + 1) * TICK_NS  # relative; the test adds its running clock
        parts = [("joints", joints_msg(stamp), "tick"), ("imu", imu_msg(stamp), "tick"),
                 ("contacts", contacts_msg(stamp), "tick")]
        for _ in range(draw(st.integers(0, 3))):
            kind, msg = draw(malformed(stamp))
            parts.append((kind, msg, "bad"))
        if k > 0:  # the tick before is complete: stale from now on
            for _ in range(draw(st.integers(0, 2))):
                back = draw(st.sampled_from([TICK_NS + 1, 2 * TICK_NS, 10**12]))
                kind = draw(st.sampled_from(["joints", "imu", "contacts"]))
                parts.append((kind, {"joints": joints_msg, "imu": imu_msg, "contacts": contacts_msg}[kind](
                    stamp - back), "past"))
            if draw(st.booleans()):
                ahead = draw(st.sampled_from([MAX_AHEAD_NS + TICK_NS, 10**15, 2**62]))
                parts.append(("joints", joints_msg(stamp + ahead), "future"))
            if draw(st.booleans()):  # ahead within a second: held, never completed (an IMU alone)
                parts.append(("imu", imu_msg(stamp + draw(st.integers(100, 900)) * TICK_NS), "stray"))
        order = draw(st.permutations(range(len(parts))))
        items.extend(parts[i] for i in order)
    return items


def fresh_start(nodes: dict[str, Any]) -> int:
    """A new run's clock for each example: the controller as after a bridge restart (a clock of its own)."""
    node: ControllerNode = nodes["controller"]
    node.sync.reset()
    node._last_stamp = -1
    nodes["clock"][0] += 2 * MAX_AHEAD_NS
    return int(nodes["clock"][0])


def _shift(msg: Any, base: int) -> Any:
    msg.header.stamp = to_time(max(stamp_ns(msg.header.stamp), 0) + base)
    return msg


@FUZZ
@given(run=a_run())
def test_controller_answers_each_real_tick_once_and_counts_every_malformed_message(
        nodes: dict[str, Any], run: list[tuple[str, Any, str]]) -> None:
    node: ControllerNode = nodes["controller"]
    base = fresh_start(nodes)
    sent: Published = node.pub_cmd  # type: ignore[assignment]
    sent.sent.clear()
    rejected, stale, future = node.sensors.rejected_total, node.sync.dropped_stale, node.sync.dropped_future
    for kind, msg, _what in run:
        node._on_raw(kind, serialize_message(_shift(msg, base)))
    ticks = sorted({stamp_ns(m.header.stamp) for _k, m, w in run if w == "tick"})
    assert [s for s, _ in sent.sent] == ticks, "one command per real tick, none for anything else"
    assert all(e.shape == (6,) and np.all(np.isfinite(e)) for _, e in sent.sent)
    assert node.sensors.rejected_total - rejected == sum(w == "bad" for *_, w in run)
    assert node.sync.dropped_stale - stale == sum(w == "past" for *_, w in run)
    assert node.sync.dropped_future - future == sum(w == "future" for *_, w in run)
    node._publish_diagnostics()


@FUZZ
@given(data=st.one_of(st.lists(hostile_floats, max_size=40),
                      st.lists(hostile_floats, min_size=len(FIELDS), max_size=len(FIELDS)),
                      st.tuples(st.integers(0, len(FIELDS) - 1), hostile_floats).map(
                          lambda iv: [*pattern_to_array(load_pattern("x_sym").pattern)[:iv[0]], iv[1],
                                      *pattern_to_array(load_pattern("x_sym").pattern)[iv[0] + 1:]])),
       shift=hostile_floats)
def test_controller_pattern_and_phase_shift_topics_drop_and_count_malformed(
        nodes: dict[str, Any], data: list[float], shift: float) -> None:
    node: ControllerNode = nodes["controller"]
    before = node.rejected_patterns, node.dropped_phase_shifts
    node._on_phase_shift(wire(Float64(data=shift)))
    node._on_pattern(wire(Float64MultiArray(data=data)))
    accepted = node.rejected_patterns == before[0]
    if not math.isfinite(shift):
        assert node.dropped_phase_shifts > before[1]
    # Still walking on a playable pattern: a tick gives finite torques.
    base = fresh_start(nodes)
    sent: Published = node.pub_cmd  # type: ignore[assignment]
    sent.sent.clear()
    for kind, msg in (("joints", joints_msg(base)), ("imu", imu_msg(base)), ("contacts", contacts_msg(base))):
        node._on_raw(kind, serialize_message(msg))
    assert len(sent.sent) == 1 and np.all(np.isfinite(sent.sent[0][1])), (accepted, data)
    if accepted:
        node._on_pattern(wire(Float64MultiArray(data=pattern_to_array(load_pattern("x_sym").pattern))))


def _event(kind: str, t: float, stance: int, q: list[float], pitch: float, since: float,
           period: float | None, sole: float | None) -> JointState:
    return gait_event_msg.to_msg(GaitEvent(kind, t, stance, tuple(q), pitch, since, period, sole))  # type: ignore[arg-type]


plausible_event = st.builds(
    _event, st.sampled_from(["touchdown", "midstance"]), st.floats(0.0, 1e6), st.integers(0, 1),
    st.lists(st.floats(-1.5, 1.5), min_size=6, max_size=6), st.floats(-0.5, 0.5), st.floats(0.0, 2.0),
    st.none() | st.floats(0.05, 2.0), st.none() | st.floats(-0.3, 0.3))


BAD_EVENT_VALUES = {7: [math.nan, math.inf, 2.0, -1.0, 0.5], 8: [math.nan, math.inf, -0.01],
                    9: [math.inf, -math.inf, 0.0, -1.0], 10: [math.inf, -math.inf]}


@st.composite
def odd_event(draw: st.DrawFn) -> tuple[JointState, bool]:
    """(an event message, whether it is malformed): bad kinds, names, lengths and values; or an event
    stamped in the past or the future, which is no reason to drop it (the stamp is only logged)."""
    msg = draw(plausible_event)
    what = draw(st.sampled_from(["kind", "names", "length", "value", "empty", "stamp"]))
    if what == "kind":
        msg.header.frame_id = draw(st.text(max_size=12).filter(lambda k: k not in ("touchdown", "midstance")))
    elif what == "names":
        msg.name = draw(st.lists(st.text(max_size=8), max_size=12).filter(lambda n: tuple(n) != gait_event_msg.NAMES))
    elif what == "length":
        msg.position = list(msg.position)[: draw(st.integers(0, 10))]
    elif what == "empty":
        msg.name, msg.position = [], []
    elif what == "stamp":
        msg.header.stamp = to_time(draw(st.sampled_from([0, 1, 2**62])))
        return msg, False
    else:
        p = list(msg.position)
        i = draw(st.integers(0, 10))
        p[i] = draw(st.sampled_from(BAD_EVENT_VALUES.get(i, [math.nan, math.inf, -math.inf])))
        msg.position = p
    return msg, True


@FUZZ
@given(good=plausible_event, odd=odd_event(), pattern=st.lists(hostile_floats, max_size=30))
def test_supervisor_drops_and_counts_malformed_events_and_patterns(
        nodes: dict[str, Any], good: JointState, odd: tuple[JointState, bool], pattern: list[float]) -> None:
    node: SupervisorNode = nodes["supervisor"]
    rejected_events, rejected_patterns = node.rejected_events, node.rejected_patterns
    msg, malformed = odd
    node._on_event(wire(msg))
    assert node.rejected_events - rejected_events == int(malformed)
    node._on_event(wire(good))  # a real event is still decided on
    assert node.rejected_events - rejected_events == int(malformed)
    node._on_pattern(wire(Float64MultiArray(data=pattern)))
    assert node.rejected_patterns - rejected_patterns == 1  # a random array is never a pattern
    node._publish_diagnostics()

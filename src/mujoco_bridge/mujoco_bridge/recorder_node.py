"""``/recorder``: records graph topics into a crash-safe rosbag2 (MCAP) bag.

Thin rclpy plumbing around ``mujoco_bridge.bag.BagWriter``. Callbacks only take the
raw CDR bytes and a clock reading; nothing is deserialized and nothing is published
on the control path (only rclpy's default /rosout and /parameter_events exist).

Log time of a message is the node clock at receipt (sim time when use_sim_time is
true, so /clock drives it). With use_sim_time, messages that arrive before the
first /clock (node clock still 0) are held in a bounded queue and written at the
first valid clock reading, so they sort at the start of the sim timeline instead of
at epoch 0; if no /clock ever arrives they are written at their wall receipt time
on shutdown (then the whole bag is wall-clocked).
"""

from __future__ import annotations

import importlib
import math
import os
import re
import sys
import time
from collections import deque
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.context import Context
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message

from mujoco_bridge.bag import BagWriter, qos_yaml
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.state_msgs import Topic

DISCOVERY_PERIOD_S = 0.2  # wall time between graph polls
HISTORY_DEPTH = 1000  # deep enough that a busy executor never drops best-effort samples
WALL_FLUSH_S = 1.0  # also flush on wall time so an idle (paused-sim) recorder has nothing pending
PRE_CLOCK_LIMIT = 10_000  # messages held while waiting for the first /clock
# The recorder's DDS participant (a user's own FASTRTPS_DEFAULT_PROFILES_FILE wins): its shared-memory
# port is declared dead by the other nodes only after 60 s of silence, not Fast DDS's 1 s. A recorder
# stopped for a second or two (SIGSTOP, a loaded machine) then only drops what its port cannot hold,
# counted; with 1 s the writers regenerated its port, held the lockstep up ~2 s doing so, and once (CI)
# nothing reached it again for the rest of the run (tests/test_faults.py).
FASTDDS_PROFILES_ENV = "FASTRTPS_DEFAULT_PROFILES_FILE"
FASTDDS_PROFILE = Path(__file__).with_name("recorder_fastdds.xml")


def _ns_to_dict(ns: int) -> dict[str, int]:
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def qos_to_dict(qos: QoSProfile) -> dict[str, Any]:
    """An offered QoS profile as rosbag2 (v9 metadata) writes it."""
    return {
        "history": qos.history.name.lower(),
        "depth": int(qos.depth),
        "reliability": qos.reliability.name.lower(),
        "durability": qos.durability.name.lower(),
        "deadline": _ns_to_dict(qos.deadline.nanoseconds),
        "lifespan": _ns_to_dict(qos.lifespan.nanoseconds),
        "liveliness": qos.liveliness.name.lower(),
        "liveliness_lease_duration": _ns_to_dict(qos.liveliness_lease_duration.nanoseconds),
        "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions),
    }


def subscription_qos(offered: list[QoSProfile]) -> QoSProfile:
    """A QoS that matches every publisher (like rosbag2's adaptive QoS), with a deep history."""
    best_effort = any(q.reliability == ReliabilityPolicy.BEST_EFFORT for q in offered)
    latched = bool(offered) and all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=HISTORY_DEPTH,
        reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


def default_bag_dir(scenario: str, now: datetime | None = None) -> Path:
    """``bags/<UTC %Y%m%dT%H%M%SZ>_<scenario>`` relative to the working directory."""
    stamp = (now or datetime.now(UTC)).strftime("%Y%m%dT%H%M%SZ")
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", scenario) or "run"
    return Path("bags") / f"{stamp}_{safe}"


def check_flush_period(value: object) -> str | None:
    """Reason why ``value`` is not a valid flush_period_s, or None if it is."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return f"flush_period_s must be a double, got {value!r}"
    if math.isnan(value) or not 0.0 < value <= 1.0:
        return f"flush_period_s must be in (0, 1] s, got {value!r}"
    return None


class Recorder(Node):
    """Subscribes (raw) to matching topics as they appear and writes them to a bag."""

    def __init__(self, context: Context | None = None, direct_topics: Sequence[Topic] = (), **node_kwargs: Any) -> None:
        """``direct_topics``: recorded from ``write_direct`` calls by a node of this process, never
        subscribed to (see ``record_directly``). ``node_kwargs`` go to rclpy's Node (a composed
        process gives each node its own cli_args)."""
        super().__init__("recorder", context=context, **node_kwargs)
        self.writer: BagWriter | None = None
        # Registered before declaring, so command-line overrides are validated too.
        self.add_on_set_parameters_callback(self._on_set_parameters)
        ro = ParameterDescriptor(read_only=True)
        self.declare_parameter("bag_dir", "", ro)
        self.declare_parameter("scenario", "run", ro)
        self.declare_parameter("topics", Parameter.Type.STRING_ARRAY, ro)
        robot_desc = ParameterDescriptor(read_only=True, description="robot name or YAML: also write "
                                         "/robot_description and /tf (from /joint_states, /ground_truth/odom)")
        self.declare_parameter("robot", "", robot_desc)
        flush_desc = ParameterDescriptor(description="max recorded time lost on a crash; (0, 1] s")
        self.declare_parameter("flush_period_s", 0.5, flush_desc)
        bag_dir = self.get_parameter("bag_dir").value
        scenario = self.get_parameter("scenario").value
        topics_param = self.get_parameter_or("topics", Parameter("topics", value=[])).value
        self.wanted: set[str] = set(topics_param or [])
        self.bag_dir = Path(bag_dir) if bag_dir else default_bag_dir(scenario)
        period_ns = int(self.get_parameter("flush_period_s").value * 1e9)
        self.writer = BagWriter(self.bag_dir, flush_period_ns=period_ns)
        self.tf: Any = None
        robot = self.get_parameter("robot").value
        if robot:
            from mujoco_bridge.core.robot import load_robot
            from mujoco_bridge.robot_tf import BagTf  # imports this module's qos_to_dict

            self.tf = BagTf(self.writer, load_robot(robot))
        print(f"recording to {self.bag_dir.resolve()}", flush=True)

        self.sim_time = bool(self.get_parameter("use_sim_time").value)
        self._subs: dict[str, Any] = {}
        self.hot: list[Any] = []  # every recorded subscription: served first by the spin loop
        self._sim_now_ns = 0
        self.negative_clocks = 0  # /clock messages before the epoch (not followed; see _subscribe)
        # Samples DDS reports it will never deliver (a latched writer's depth-1 history replaced
        # before it reached us, a best-effort gap), per topic: a bag short of them says so.
        self.lost: dict[str, int] = {}
        self._ignored: set[str] = set()
        self._pending: deque[tuple[int, int, bytes]] = deque(maxlen=PRE_CLOCK_LIMIT)
        self._last_wall_flush = time.monotonic()
        # Topics a node of this process hands over by call (record_directly): never subscribed to.
        self._direct: dict[str, tuple[int, Any]] = {}  # topic -> (handle, its /tf feed or None)
        self._block: Any = None  # a BlockRecorder (record_by_blocks)
        self.record_directly(direct_topics)  # before the first poll subscribes to them
        # Steady clock: discovery must run even while sim time is paused or absent.
        self.create_timer(DISCOVERY_PERIOD_S, self._poll, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._poll()

    def _on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        for p in params:
            if p.name == "flush_period_s":
                reason = check_flush_period(p.value)
                if reason:
                    return SetParametersResult(successful=False, reason=reason)
                if self.writer is not None:
                    self.writer.flush_period_ns = int(p.value * 1e9)
        return SetParametersResult(successful=True)

    def record_directly(self, topics: Sequence[Topic]) -> None:
        """Record ``topics`` from ``write_direct`` calls by a node of this process (the bridge: its
        per-tick state, the commands it takes), not from a subscription: the bag is written where
        the bytes are made, with no DDS hop and no deserialization. Their QoS is the publisher's."""
        assert self.writer is not None
        for t in topics:
            if t.name in self._subs:
                raise ValueError(f"{t.name} is already recorded from a subscription")
            handle = self.writer.add_topic(t.name, t.type_name, qos_yaml([qos_to_dict(t.qos)]))
            self._direct[t.name] = (handle, self._tf_feed(t.name, t.type_name, t.msg_type))

    def write_direct(self, stamp_ns: int, payloads: Sequence[tuple[Topic, bytes]]) -> None:
        """The payloads of one tick, logged at its sim time ``stamp_ns`` (the caller's clock is the
        bag's: there is no /clock subscription to follow)."""
        assert self.writer is not None
        self._sim_now_ns = stamp_ns
        while self._pending:
            h, _wall, data = self._pending.popleft()
            self.writer.write_raw(h, stamp_ns, data)
        direct = self._direct
        items: list[tuple[int, bytes]] = []
        for topic, data in payloads:
            handle, tf_feed = direct[topic.name]
            items.append((handle, data))
            if tf_feed is not None:
                items += tf_feed(data)
        self.writer.write_batch(stamp_ns, items)

    def record_by_blocks(self, sim: Any) -> Any:
        """A ``BlockRecorder`` for ``sim``'s per-tick topics, the command and the reference (all
        recorded directly): a composed bridge and controller capture each tick's arrays into it
        instead of handing over payloads, and it writes a block of ticks at a time, as an
        in-process run does. Anything else this recorder writes (a message from a subscription,
        the wall-time flush, the close) writes the captured ticks first, so the bag's order is
        the per-tick path's. The bridge sets the log time of what arrives meanwhile
        (``set_time``)."""
        from mujoco_bridge.block_recorder import BlockRecorder  # imports inproc_recorder, which imports this

        # What a BlockRecorder uses of a recorder (Node.handle is rclpy's own: not overridden).
        # The messages held for want of a clock go at the next tick's time (set_time), not at a block's.
        target = SimpleNamespace(writer=self.writer, tf=self.tf, handle=self.direct_handle,
                                 write_pending=lambda: None, close=self.close)
        self._block = BlockRecorder(target, sim)
        return self._block

    def direct_handle(self, topic: Topic) -> int:
        """The bag handle of a topic recorded directly."""
        return self._direct[topic.name][0]  # type: ignore[no-any-return]

    def _write_held(self) -> None:
        """Messages held for want of a clock, at the current sim time."""
        assert self.writer is not None
        while self._pending:
            h, _wall, data = self._pending.popleft()
            self.writer.write_raw(h, self._sim_now_ns, data)

    def set_time(self, stamp_ns: int) -> None:
        """The sim time of the tick a block is about to capture: the log time of what arrives until
        the next (as ``write_direct``'s stamp is), and of the messages held for want of a clock."""
        self._sim_now_ns = stamp_ns
        if self._pending:
            if self._block is not None:
                self._block.flush()
            self._write_held()

    @property
    def direct_topics(self) -> set[str]:
        return set(self._direct)

    def require_direct(self, topics: Sequence[Topic]) -> None:
        """ValueError unless every one of ``topics`` is recorded from ``write_direct`` calls."""
        missing = {t.name for t in topics} - self._direct.keys()
        if missing:
            raise ValueError(f"the recorder does not record {sorted(missing)} directly")

    def _matches(self, topic: str) -> bool:
        if topic in self._direct:
            return False
        if self.tf is not None and topic in ("/tf", "/robot_description"):
            return False  # written by this recorder itself (mujoco_bridge.robot_tf)
        if self.wanted:
            return topic in self.wanted
        return not any(part.startswith("_") for part in topic.split("/"))  # hidden topics, as rosbag2

    def _poll(self) -> None:
        """Subscribe to newly seen topics; flush on wall time if sim time stands still."""
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subs or topic in self._ignored or not self._matches(topic):
                continue
            pubs = self.get_publishers_info_by_topic(topic)
            if pubs:  # without a publisher there is no offered QoS to match yet
                self._subscribe(topic, types, [p.qos_profile for p in pubs])
        if time.monotonic() - self._last_wall_flush >= WALL_FLUSH_S and self.writer is not None:
            if self._block is not None:
                self._block.flush()
            self.writer.flush()
            self._last_wall_flush = time.monotonic()

    def _subscribe(self, topic: str, types: list[str], offered: list[QoSProfile]) -> None:
        msgtype = types[0]
        if len(types) > 1:
            self.get_logger().warning(f"{topic}: several types {types}; recording {msgtype}")
        assert self.writer is not None
        try:
            pkg, _, name = msgtype.split("/")
            cls = getattr(importlib.import_module(f"{pkg}.msg"), name)
            handle = self.writer.add_topic(topic, msgtype, qos_yaml([qos_to_dict(q) for q in offered]))
        except (ValueError, ImportError, AttributeError) as err:
            self.get_logger().warning(f"not recording {topic} ({msgtype}): {err}")
            self._ignored.add(topic)
            return

        is_clock = topic == "/clock" and msgtype == "rosgraph_msgs/msg/Clock"
        tf_feed = self._tf_feed(topic, msgtype, cls)

        def on_msg(raw: bytes, h: int = handle) -> None:
            if is_clock:  # our own clock: log times need no time-source round trip
                stamp = deserialize_message(raw, cls).clock
                now = stamp.sec * 1_000_000_000 + stamp.nanosec
                if now < 0:  # no log time (MCAP's are unsigned): recorded, the clock not followed
                    self.negative_clocks += 1
                    if self.negative_clocks == 1:
                        self.get_logger().warning(f"/clock at a negative time ({stamp.sec} s): not followed")
                else:
                    self._sim_now_ns = now
            self._on_msg(h, raw)
            if tf_feed is not None:
                for h_tf, data in tf_feed(raw):
                    self._on_msg(h_tf, data)

        def on_lost(info: Any, name: str = topic) -> None:
            self.lost[name] = self.lost.get(name, 0) + int(info.total_count_change)

        self._subs[topic] = self.create_subscription(
            cls, topic, on_msg, subscription_qos(offered), raw=True,
            event_callbacks=SubscriptionEventCallbacks(message_lost=on_lost, use_default_callbacks=False))
        self.hot.append(self._subs[topic])
        self.get_logger().info(f"recording {topic} [{msgtype}]")

    def _tf_feed(self, topic: str, msgtype: str, cls: Any) -> Any:
        """For /joint_states and /ground_truth/odom when writing /tf: raw message -> /tf records.

        The header stamp is read from the CDR directly, so only the messages of a tick that gets
        a tree (one per 10 ms) are read; those shaped like one already deserialized are read in
        place (cdr_reader)."""
        from mujoco_bridge.cdr_reader import LearnedLayout
        from mujoco_bridge.robot_tf import JOINT_STATES_TOPIC, ODOM_TOPIC, header_stamp_ns

        tf = self.tf
        if tf is None:
            return None
        if topic == JOINT_STATES_TOPIC and msgtype == "sensor_msgs/msg/JointState":
            joint_layout = LearnedLayout(msgtype, ("position",))
            names: list[str] = []

            def joints(raw: bytes) -> list[tuple[int, bytes]]:
                stamp = header_stamp_ns(raw)
                if not tf.due(stamp):
                    return []
                fast = joint_layout.read(raw)
                if fast is not None:
                    return tf.joints(stamp, names, fast[1][0])  # type: ignore[no-any-return]
                m = deserialize_message(raw, cls)
                if len(m.name) == len(m.position):
                    names[:] = m.name
                    joint_layout.learn(raw)
                return tf.joints(stamp, m.name, m.position)  # type: ignore[no-any-return]
            return joints
        if topic == ODOM_TOPIC and msgtype == "nav_msgs/msg/Odometry":
            odom_layout = LearnedLayout(msgtype, ("position", "orientation"))

            def base(raw: bytes) -> list[tuple[int, bytes]]:
                stamp = header_stamp_ns(raw)
                if not tf.due(stamp):
                    return []
                fast = odom_layout.read(raw)
                if fast is not None:
                    return tf.base(stamp, fast[1][0].tolist(), fast[1][1].tolist())  # type: ignore[no-any-return]
                pose = deserialize_message(raw, cls).pose.pose
                odom_layout.learn(raw)
                p, q = pose.position, pose.orientation
                return tf.base(stamp, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w))  # type: ignore[no-any-return]
            return base
        return None

    def _on_msg(self, handle: int, raw: bytes) -> None:
        assert self.writer is not None
        # Sim time from our own /clock subscription: the node's time source is served only
        # between hot-path spins, which would smear log times by up to 10 ms.
        now = self._sim_now_ns if self.sim_time else time.time_ns()
        if self.sim_time and now == 0:  # no /clock yet, see module docstring
            self._pending.append((handle, time.time_ns(), raw))
            return
        if self._block is not None:
            self._block.flush()  # the ticks before this message go first, as they would per tick
        while self._pending:
            h, _wall, data = self._pending.popleft()
            self.writer.write_raw(h, now, data)
        self.writer.write_raw(handle, now, raw)

    def close(self) -> Path:
        """Write out held messages, close the bag (metadata.yaml) and return its path."""
        assert self.writer is not None
        if self._block is not None:
            self._block.finish()
        while self._pending:  # no /clock ever came: wall receipt times are all we have
            h, wall, data = self._pending.popleft()
            self.writer.write_raw(h, wall, data)
        self.writer.close()
        return self.bag_dir.resolve()


def close(node: Recorder) -> None:
    """Close the bag and say where it is (and what was not followed)."""
    print(f"bag closed: {node.close()}", flush=True)
    if node.lost:
        print(f"messages DDS lost before the recorder: {dict(sorted(node.lost.items()))}", flush=True)
    if node.negative_clocks:
        print(f"/clock messages at a negative time (recorded, not followed): {node.negative_clocks}", flush=True)


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``recorder``: record until SIGINT/SIGTERM, then close the bag; exit 0.

    A bad parameter or an existing bag_dir is one line and exit 2, no traceback."""
    os.environ.setdefault(FASTDDS_PROFILES_ENV, str(FASTDDS_PROFILE))  # before rclpy.init() reads it
    return run_node("recorder", Recorder, lambda n: n.hot, argv=argv, on_exit=close, startup_errors=(Exception,))


if __name__ == "__main__":
    sys.exit(main())

"""``tfs replay BAG``: republish a bag on its original topics, paced by its sim time.

Raw CDR payloads go out unchanged (no deserialization) through one rclpy
publisher per topic, created with the QoS the original publisher offered
(reliability, durability, liveliness, deadline/lifespan from metadata.yaml),
so live nodes or another recorder see what the bridge published. The bag's
own /clock is replayed with it: nodes with use_sim_time follow the bag.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from mujoco_bridge.bag.reader import BagError, open_reader
from mujoco_bridge.cli.argtypes import nonnegative_float
from mujoco_bridge.rosenv import ensure_local_dds

REPLAY_DEPTH = 1000  # metadata stores depth 0 (DDS does not report it): deep enough that no burst is cut
_INFINITE_S = 9223372036  # rosbag2 writes "no deadline / lifespan" as this many seconds
# Every node publishes these itself; replaying old ones would mix with the live ones.
SKIPPED_BY_DEFAULT = ("/rosout", "/parameter_events")


def qos_from_offered(profiles: list[Any]) -> Any:
    """An rclpy QoSProfile from the rosbags offered profiles of a connection (first profile wins)."""
    from rclpy.duration import Duration
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy

    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=REPLAY_DEPTH)
    if not profiles:
        return qos
    p = profiles[0]
    qos.reliability = (ReliabilityPolicy.BEST_EFFORT if p.reliability.name == "BEST_EFFORT"
                       else ReliabilityPolicy.RELIABLE)
    qos.durability = (DurabilityPolicy.TRANSIENT_LOCAL if p.durability.name == "TRANSIENT_LOCAL"
                      else DurabilityPolicy.VOLATILE)
    if p.liveliness.name == "MANUAL_BY_TOPIC":
        qos.liveliness = LivelinessPolicy.MANUAL_BY_TOPIC
    for attr in ("deadline", "lifespan"):
        t = getattr(p, attr)
        if 0 < t.sec < _INFINITE_S:
            setattr(qos, attr, Duration(seconds=t.sec, nanoseconds=t.nsec))
    return qos


def _message_class(msgtype: str) -> Any:
    """The rclpy class of ``pkg/msg/Name``, or None when the package is not installed."""
    pkg, _, name = msgtype.split("/")
    try:
        return getattr(__import__(f"{pkg}.msg", fromlist=[name]), name)
    except (ImportError, AttributeError):
        return None


def _with_python_types(conns: list[Any]) -> tuple[list[Any], list[str]]:
    """The connections whose type rclpy can publish, and the topics of the others."""
    kept = [c for c in conns if _message_class(c.msgtype) is not None]
    return kept, sorted({c.topic for c in conns} - {c.topic for c in kept})


def replay(bag: Path | str, rate: float = 1.0, topics: list[str] | None = None, wait_for_subscribers: int = 0,
           wait_timeout_s: float = 10.0, linger_s: float = 0.5) -> int:
    """Publish the bag's messages in log-time order; returns the number published."""
    import rclpy
    from rclpy.node import Node

    ensure_local_dds()
    with open_reader(bag) as reader:
        wanted = set(topics) if topics else None
        conns = [c for c in reader.connections
                 if (c.topic in wanted if wanted is not None else c.topic not in SKIPPED_BY_DEFAULT)]
        if wanted:
            missing = wanted - {c.topic for c in conns}
            if missing:
                raise BagError(bag, f"topics not in the bag: {sorted(missing)}")
        conns, untyped = _with_python_types(conns)
        if untyped and wanted:
            raise BagError(bag, f"no Python message type here for {untyped} (no such ROS package installed)")
        if untyped:  # /tf: tf2_msgs has no wheel; the recorder that re-records it writes its own /tf
            print(f"tfs replay: not replaying {', '.join(untyped)} (no Python message type here)", file=sys.stderr)
        if not conns:
            raise BagError(bag, "no topics to replay")
        rclpy.init()
        node = Node("tfs_replay")
        try:
            pubs: dict[int, Any] = {}
            by_topic: dict[str, Any] = {}
            for c in conns:
                if c.topic not in by_topic:
                    cls = _message_class(c.msgtype)
                    by_topic[c.topic] = node.create_publisher(cls, c.topic, qos_from_offered(
                        list(getattr(c.ext, "offered_qos_profiles", []) or [])))
                pubs[c.id] = by_topic[c.topic]
            if wait_for_subscribers:  # so a recorder started alongside misses nothing
                end = time.monotonic() + wait_timeout_s
                while time.monotonic() < end and any(
                        p.get_subscription_count() < wait_for_subscribers for p in by_topic.values()):
                    rclpy.spin_once(node, timeout_sec=0.05)
                # A recorder goes on subscribing to other topics (ours: /rosout, /parameter_events)
                # after these; creating subscriptions stalls it, and a stall while we stream loses
                # best-effort messages. The bridge waits the same way (START_SETTLE_S).
                settle = time.monotonic() + 1.0
                while time.monotonic() < settle:
                    rclpy.spin_once(node, timeout_sec=0.05)
            n = 0
            wall0 = time.monotonic()
            t_first: int | None = None
            for conn, stamp, raw in reader.messages(connections=conns):
                if t_first is None:
                    t_first = stamp
                if rate > 0:
                    delay = wall0 + (stamp - t_first) * 1e-9 / rate - time.monotonic()
                    if delay > 0:
                        time.sleep(delay)
                pubs[conn.id].publish(bytes(raw))  # serialized payload: rclpy sends it as is
                n += 1
            time.sleep(linger_s)  # let the last samples leave before the publishers go
            return n
        finally:
            node.destroy_node()
            rclpy.try_shutdown()


def _run(args: argparse.Namespace) -> int:
    if args.rate < 0:
        print("tfs replay: error: --rate must be >= 0 (0 = as fast as possible)", file=sys.stderr)
        return 2
    try:
        n = replay(args.bag, args.rate, args.topics, args.wait_for_subscribers)
    except BagError as err:
        print(f"tfs replay: error: {err}", file=sys.stderr)
        return 2
    print(f"replayed {n} messages from {args.bag}")
    return 0


def register(subparsers: Any) -> None:
    """Add ``replay`` to the ``tfs`` parser."""
    p = subparsers.add_parser("replay", help="republish a bag on its topics (with its /clock)")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--rate", type=nonnegative_float, default=1.0,
                   help="sim time per wall time (0: as fast as possible)")
    p.add_argument("--topics", nargs="+", help="only these topics (default: all but /rosout, /parameter_events)")
    p.add_argument("--wait-for-subscribers", type=int, default=0, metavar="N",
                   help="before publishing, wait (up to 10 s) until every topic has N subscribers")
    p.set_defaults(func=_run)

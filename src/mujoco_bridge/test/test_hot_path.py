"""The hot-path spin loop serves what is not hot promptly: every ready callback at a housekeeping,
a node without per-tick traffic from its executor at once, an awaited decision as it comes.

A supervisor's acknowledgement of a gait event crosses three nodes while the controller holds a
tick; polled one callback per 10-ms housekeeping, each hop lost up to tens of ms (holds of 50-100
ms in the undulating-terrain graph, some past supervisor_wait_s)."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from typing import Any

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription
from std_msgs.msg import Float64

from mujoco_bridge.hot_path import HotPathSpinner

QOS = QoSProfile(depth=50)


@pytest.fixture
def nodes() -> Iterator[tuple[Node, Node]]:
    rclpy.init(args=[])
    a, b = Node("hot_path_test_sub"), Node("hot_path_test_pub")
    try:
        yield a, b
    finally:
        a.destroy_node()
        b.destroy_node()
        rclpy.try_shutdown()


def _topic(node: Node, peer: Node, topic: str, got: list[float]) -> tuple[Publisher, Subscription]:
    """``node`` subscribed to ``topic`` (appending to ``got``), ``peer``'s publisher, matched."""
    sub = node.create_subscription(Float64, topic, lambda m: got.append(m.data), QOS)
    pub = peer.create_publisher(Float64, topic, QOS)
    deadline = time.monotonic() + 5.0
    while node.count_publishers(topic) == 0 and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(0.2)  # matched both ways
    return pub, sub


def _spinner(node: Node, hot: list[Subscription], **kwargs: Any) -> HotPathSpinner:
    """A spinner whose first housekeeping is done: the next is an hour away."""
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = HotPathSpinner(node, hot, executor, housekeeping_period_s=3600.0, **kwargs)
    spinner.housekeeping()
    return spinner


def _spin_until(spinner: HotPathSpinner, cond: Callable[[], bool], seconds: float = 3.0) -> None:
    end = time.monotonic() + seconds
    while not cond() and time.monotonic() < end:
        spinner.spin_once(0.1)


def test_an_idle_node_serves_every_ready_callback_when_it_wakes(nodes: tuple[Node, Node]) -> None:
    node, peer = nodes
    got: list[float] = []
    pub, _ = _topic(node, peer, "/slow", got)
    spinner = _spinner(node, [])
    for i in range(5):
        pub.publish(Float64(data=float(i)))
    time.sleep(0.2)
    spinner.spin_once(0.1)
    assert got == [0.0, 1.0, 2.0, 3.0, 4.0]  # one wake-up: all five, not one


@pytest.mark.parametrize("sim_time", [False, True])
def test_a_node_without_hot_subscriptions_answers_at_once(nodes: tuple[Node, Node], sim_time: bool) -> None:
    node, peer = nodes
    node.set_parameters([Parameter("use_sim_time", value=sim_time)])  # True: a /clock subscription too
    got: list[float] = []
    pub, _ = _topic(node, peer, "/slow", got)
    spinner = _spinner(node, [])
    pub.publish(Float64(data=7.0))
    _spin_until(spinner, lambda: bool(got))
    assert got == [7.0]  # served after the wait itself, not at a housekeeping


def test_an_awaited_subscription_is_taken_as_it_comes(nodes: tuple[Node, Node]) -> None:
    node, peer = nodes
    got: list[float] = []
    hot = node.create_subscription(Float64, "/hot", lambda m: None, QOS)
    pub, awaited = _topic(node, peer, "/decision", got)
    waiting = [True]
    spinner = _spinner(node, [hot], awaited=lambda: [awaited] if waiting[0] else [])
    pub.publish(Float64(data=1.0))
    _spin_until(spinner, lambda: bool(got))
    assert got == [1.0]
    waiting[0] = False  # no longer awaited: left to the (hour-away) housekeeping
    pub.publish(Float64(data=2.0))
    end = time.monotonic() + 0.5
    while time.monotonic() < end:
        spinner.spin_once(0.05)
    assert got == [1.0]

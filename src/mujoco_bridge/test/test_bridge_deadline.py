"""The lockstep deadline: a command already waiting when the deadline timer fires is not late.

On a loaded machine the bridge itself can be kept off the CPU past its deadline; the
command and the timer then become ready together, and the executor serves timers
first. Counting that command late (and re-sending the state) would blame the
controller for the bridge's own stall.
"""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest
import rclpy
from rclpy.node import Node
from sensor_msgs.msg import JointState

from mujoco_bridge.bridge_node import BridgeNode
from mujoco_bridge.core.robot import JOINT_NAMES
from mujoco_bridge.state_msgs import JOINT_COMMANDS, to_time


@pytest.fixture
def graph() -> Iterator[tuple[BridgeNode, Node]]:
    rclpy.init(args=["--ros-args", "-p", "wait_for_node:=''"])
    bridge, controller = BridgeNode(), Node("fake_controller")
    try:
        yield bridge, controller
    finally:
        bridge.destroy_node()
        controller.destroy_node()
        rclpy.try_shutdown()


def _command(stamp_ns: int) -> JointState:
    msg = JointState(name=list(JOINT_NAMES), effort=[0.0] * len(JOINT_NAMES))
    msg.header.stamp = to_time(stamp_ns)
    return msg


def _wait_queued(bridge: BridgeNode) -> None:
    """Until the command is in the bridge's subscription queue (nothing spun, nothing taken)."""
    from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
    ws = _rclpy.WaitSet(1, 0, 0, 0, 0, 0, bridge.context.handle)
    with bridge.sub_commands.handle:
        ws.add_subscription(bridge.sub_commands.handle)
    ws.wait(2_000_000_000)
    assert ws.get_ready_entities("subscription"), "the command never reached the bridge"


def test_a_waiting_command_is_stepped_not_counted_late(graph: tuple[BridgeNode, Node]) -> None:
    bridge, controller = graph
    pub = controller.create_publisher(JointState, JOINT_COMMANDS.name, JOINT_COMMANDS.qos)
    deadline = time.monotonic() + 5.0
    while bridge.sub_commands.get_publisher_count() == 0 and time.monotonic() < deadline:
        time.sleep(0.01)
    bridge._started = bridge._ever_commanded = True  # mid-run: tick 0 out, commands answered so far
    tick = bridge.sim.tick
    pub.publish(_command(bridge.sim.clock_ns))
    _wait_queued(bridge)
    bridge._published_at = time.monotonic() - 10 * bridge.deadline_s  # the bridge was held up
    bridge._on_timer()
    assert bridge.sim.tick == tick + 1
    assert bridge.late_commands == 0
    assert bridge.slowest_round_trip_s >= 10 * bridge.deadline_s  # the stall shows, as a round trip

    bridge._published_at = time.monotonic() - 10 * bridge.deadline_s  # nothing sent this time
    bridge._on_timer()
    assert bridge.sim.tick == tick + 1
    assert bridge.late_commands == 1

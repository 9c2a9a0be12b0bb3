"""What the learner nodes (/tfs_balance_agent, /tfs_stride_agent) share: their link to the graph.

A learner reaches ``/tfs_pattern_gen`` through its parameter services first; only then does it
subscribe to ``/gait_events`` and advertise its action topic, which a walk's bridge waits for
before tick 0 (``wait_for_topics``), so no touch-down comes before the agent can act. Malformed
gait events are dropped, counted and logged (``gait_event_msg.EventReader``). Plumbing only.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from mujoco_bridge.diagnostics import status_array
from mujoco_bridge.state_msgs import RELIABLE_QOS
from tfs_controller import gait_event_msg
from tfs_controller.parameter_sender import ParameterSender

PATTERN_NODE = "/tfs_pattern_gen"


class LearnerLink:
    def __init__(self, node: Node, action_topic: str, on_event: Callable[[JointState], None],
                 deciding: str = "deciding at each touch-down") -> None:
        self.node = node
        self.action_topic = action_topic
        self.on_event = on_event
        self.deciding = deciding
        self.sender = ParameterSender(node, PATTERN_NODE)
        self.events = gait_event_msg.EventReader(node.get_logger())
        self.pub_action: Any = None  # made once connected
        self.pub_diag = node.create_publisher(DiagnosticArray, "/diagnostics", RELIABLE_QOS)
        self._timer = node.create_timer(0.05, self._connect, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _connect(self) -> None:
        if not self.sender.client.services_are_ready():
            return
        self._timer.cancel()
        self.node.create_subscription(JointState, "/gait_events", self.on_event, RELIABLE_QOS)
        self.pub_action = self.node.create_publisher(Float64, self.action_topic, RELIABLE_QOS)
        self.node.get_logger().info(f"connected to {PATTERN_NODE}: {self.deciding}")

    def publish_action(self, value: float) -> None:
        """The decision, for the bag (none before connecting: no /gait_events subscription then)."""
        if self.pub_action is not None:
            self.pub_action.publish(Float64(data=float(value)))

    def publish_diagnostics(self, name: str, values: dict[str, Any], warn: bool) -> None:
        self.pub_diag.publish(status_array(self.node, name, values, warn=warn))

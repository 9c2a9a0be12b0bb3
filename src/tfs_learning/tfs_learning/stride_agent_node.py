"""/tfs_stride_agent: the stride-frequency learner in the walking graph (message plumbing only).

At each touch-down on /gait_events (a controller started with ``stride_sensing`` puts the stride
agent's sensed state there: theta_P, V_P, the push-force estimate and the step's constraint
measures, ``tfs_controller.core.stride_sensing``) the agent (``tfs_learning.core.stride_agent``,
the object an in-process ``tfs walk --agent stride`` asks, through the same
``stride_runner.decide_at_touchdown``) closes its last decision and chooses omega_h for the next
step. It goes to /tfs_pattern_gen through its parameter service, as the supervisor's changes do,
and is published on ``/tfs_stride_agent/omega_h_rad_s`` (std_msgs/Float64) so the bag holds the
decisions. The omega_h in force is read from /tfs_pattern.

``learn`` on: each touch-down's reward (eq 5.1) updates the CMAC online; the run's end leaves
the last decision open (this node senses no fall) and it is dropped. ``save_on_exit``: the
policy is written there when the node stops.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from mujoco_bridge.core.param_spec import ParamSpec
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.ros_params import declare_params
from tfs_learning.learner_link import LearnerLink
from tfs_learning.stride_runner import decide_at_touchdown, load_stride_policy
from tfs_pattern_gen.core.pattern_msg import pattern_from_array

PATTERN_NODE = "/tfs_pattern_gen"
ACTION_TOPIC = "/tfs_stride_agent/omega_h_rad_s"
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

STRIDE_AGENT_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("robot", "nusbip", "robot name (shipped) or path to a robot YAML", read_only=True),
    ParamSpec("pattern", "x_sym", "the basic pattern the policy was trained on", read_only=True),
    ParamSpec("policy", "", "policy file (.npz; empty: the shipped one for robot and pattern); may be changed "
              "while walking: a file that is missing, corrupt or for another robot or pattern is refused, the "
              "agent in use kept"),
    ParamSpec("learn", False, "online CMAC updates at each touch-down (eq 5.1)"),
    ParamSpec("save_on_exit", "", "write the policy here when the node stops (empty: not saved)"),
)


class StrideAgentNode(Node):
    def __init__(self) -> None:
        super().__init__("tfs_stride_agent")
        p = declare_params(self, STRIDE_AGENT_PARAMS, self._on_params)
        self.robot, self.pattern_name = load_robot(p["robot"]), str(p["pattern"])
        self.agent, self.policy_path = load_stride_policy(p["policy"] or None, self.robot,
                                                          self.pattern_name)  # ValueError: exit 2
        self.agent.learning = bool(p["learn"])
        self.save_on_exit: str = p["save_on_exit"]
        self.link = LearnerLink(self, ACTION_TOPIC, self._on_event, "deciding omega_h at each touch-down")
        self.sender, self.events = self.link.sender, self.link.events
        self.decisions = 0
        self.events_without_state = 0  # a touch-down without the stride state (no stride_sensing)
        self.rejected_patterns = 0
        self.omega_now: float | None = None  # from /tfs_pattern
        self.last_omega = float("nan")
        self.create_subscription(Float64MultiArray, "/tfs_pattern", self._on_pattern, LATCHED)
        self.create_timer(1.0, self._publish_diagnostics)
        self.get_logger().info(f"policy {self.policy_path} (learning {'on' if self.agent.learning else 'off'})")

    def _on_params(self, changes: dict[str, Any]) -> None:
        """Online changes; a ValueError refuses them all, the old values kept (ros_params)."""
        if not hasattr(self, "agent"):
            return  # start-up values, applied in __init__
        if "policy" in changes:
            agent, path = load_stride_policy(changes["policy"] or None, self.robot, self.pattern_name)
            agent.learning = bool(changes.get("learn", self.agent.learning))
            self.agent, self.policy_path = agent, path
            self.get_logger().info(f"policy {path} (learning {'on' if agent.learning else 'off'})")
        if "learn" in changes:
            self.agent.learning = bool(changes["learn"])
        self.save_on_exit = changes.get("save_on_exit", getattr(self, "save_on_exit", ""))

    def _on_pattern(self, msg: Float64MultiArray) -> None:
        try:
            pattern, _ = pattern_from_array(msg.data)
        except ValueError as err:
            self.rejected_patterns += 1
            self.get_logger().error(f"/tfs_pattern dropped: {err}")
            return
        self.omega_now = pattern.omega_h_rad_s

    def _on_event(self, msg: JointState) -> None:
        event = self.events.read(msg)
        if event is None or event.kind != "touchdown":
            return
        if event.stride is None or self.omega_now is None:
            self.events_without_state += 1
            return
        omega = decide_at_touchdown(self.agent, event.stride, self.omega_now)
        self.decisions += 1
        self.last_omega = omega
        self.link.publish_action(omega)
        self.sender.send({"omega_h_rad_s": omega})  # sent even when unchanged: the controller waits for it

    def _publish_diagnostics(self) -> None:
        values = {"decisions": self.decisions, "refused_changes": self.sender.refused,
                  "rejected_events": self.events.rejected, "events_without_state": self.events_without_state,
                  "rejected_patterns": self.rejected_patterns, "last_omega_h_rad_s": f"{self.last_omega:.3f}",
                  "last_source": self.agent.last_source, "learning": self.agent.learning,
                  "policy": str(self.policy_path)}
        bad = self.events.rejected or self.events_without_state or self.rejected_patterns
        self.link.publish_diagnostics("tfs_stride_agent: decisions", values, warn=bool(bad))

    def save(self) -> None:
        if not self.save_on_exit:
            return
        self.agent.learn_cancelled()
        path = Path(self.save_on_exit)
        self.agent.save(path, {"saved_by": "tfs_stride_agent", "decisions": self.decisions,
                               "from_policy": str(self.policy_path), "pattern": self.agent.pattern})
        self.get_logger().info(f"policy saved: {path}")


def main(argv: list[str] | None = None) -> int:
    return run_node("tfs_stride_agent", StrideAgentNode, lambda n: [], argv=argv, on_exit=lambda n: n.save())


if __name__ == "__main__":
    sys.exit(main())

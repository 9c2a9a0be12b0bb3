"""/tfs_balance_agent: the frontal balance learner in the walking graph (message plumbing only).

At each touch-down on /gait_events (a 3D controller's carry the rolling state of 6.3.1, sensed)
the agent (``tfs_learning.core.balance_agent``, the object an in-process ``tfs walk --agent
balance`` asks) closes its last decision and decides the next step's action. The action goes to
/tfs_pattern_gen as the frontal parameter the strategy owns (``frontal_c1_rad``: eq 6.11's c1,
R1 from continuity; ``frontal_phi_m_s``: eq 7.1's phi), through its parameter services like the
supervisor's changes; the pattern reaches the controller on /tfs_pattern. Each action is also
published on ``/tfs_balance_agent/action`` (std_msgs/Float64: d c1 rad or phi m/s), so the bag
holds the decisions.

``learn`` on: the touch-down's reward updates the CMAC online (eqs 6.12-6.13); a fall ends the
run with the last decision open (this node senses no fall), which is dropped, not learnt.
``save_on_exit``: the policy is written there when the node stops.

``speed_stages`` (variable-speed walking, thesis 6.4, 7.3): at each listed touch-down the next
basic pattern takes over with its own agent; the node sends /tfs_pattern_gen its ``basic_pattern``
and that file's online values in the same call as the step's action.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from rclpy.node import Node
from sensor_msgs.msg import JointState

from mujoco_bridge.core.param_spec import ParamSpec
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.ros_params import declare_params
from tfs_learning.balance_runner import (
    StageQueue,
    frontal_parameter,
    load_balance_policy,
    load_stages,
    parse_stages_text,
)
from tfs_learning.learner_link import LearnerLink

PATTERN_NODE = "/tfs_pattern_gen"
ACTION_TOPIC = "/tfs_balance_agent/action"

BALANCE_AGENT_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("robot", "hoap1", "robot name (shipped) or path to a robot YAML", read_only=True),
    ParamSpec("pattern", "hoap1_c1_shifted", "the basic pattern the policy was trained on", read_only=True),
    ParamSpec("policy", "", "policy file (.npz; empty: the shipped one for robot, pattern and strategy)",
              read_only=True),
    ParamSpec("speed_stages", "", "variable speed: STEP:PATTERN,... the basic patterns that take over at those "
              "touch-downs, each with its shipped policy (thesis 6.4, 7.3; empty: none)", read_only=True),
    ParamSpec("stage_policy_dir", "", "the speed stages' policies (a scenario's, tfs train balance --scenario; "
              "empty: each pattern's shipped one)", read_only=True),
    ParamSpec("learn", False, "online CMAC updates at each touch-down (eqs 6.12-6.13)"),
    ParamSpec("save_on_exit", "", "write the policy here when the node stops (empty: not saved)"),
)


class BalanceAgentNode(Node):
    def __init__(self) -> None:
        super().__init__("tfs_balance_agent")
        p = declare_params(self, BALANCE_AGENT_PARAMS, self._on_params)
        loaded = load_balance_policy(p["policy"] or None, p["robot"], p["pattern"])  # ValueError: exit 2
        self.agent, self.basic, self.strategy = loaded.agent, loaded.basic, loaded.strategy
        self.policy_path = loaded.path
        self.stages = StageQueue(load_stages(
            p["robot"], self.strategy, parse_stages_text(p["speed_stages"]), agents=True,
            policy_dir=Path(p["stage_policy_dir"]) if p["stage_policy_dir"] else None))
        self._set_learning(bool(p["learn"]))
        self.touchdowns = 0
        self.save_on_exit: str = p["save_on_exit"]
        self.link = LearnerLink(self, ACTION_TOPIC, self._on_event)
        self.sender, self.events = self.link.sender, self.link.events
        self.decisions = 0
        self.events_without_state = 0  # a touch-down without the rolling state (a planar controller)
        self.last_action = 0.0
        self.create_timer(1.0, self._publish_diagnostics)
        self.get_logger().info(f"policy {self.policy_path} (strategy {self.strategy}, learning "
                               f"{'on' if self.agent.learning else 'off'})")

    def _on_params(self, changes: dict[str, Any]) -> None:
        if "learn" in changes and hasattr(self, "agent"):
            self._set_learning(bool(changes["learn"]))
            if not self.agent.learning:
                self.agent.drop_pending()
        self.save_on_exit = changes.get("save_on_exit", getattr(self, "save_on_exit", ""))

    def _set_learning(self, on: bool) -> None:
        for agent in (self.agent, *self.stages.agents()):
            agent.learning = on

    @property
    def rejected_events(self) -> int:
        return self.events.rejected

    def _on_event(self, msg: JointState) -> None:
        event = self.events.read(msg)
        if event is None:
            return
        if event.kind != "touchdown":
            return
        if event.rolling_theta_rad is None or event.rolling_theta_dot_rad_s is None:
            self.events_without_state += 1
            return
        self.touchdowns += 1
        theta, theta_dot = event.rolling_theta_rad, event.rolling_theta_dot_rad_s
        self.agent.learn(self.agent.error_state(theta, theta_dot), fell=False)
        stage: dict[str, float | str] = {}
        st = self.stages.due(self.touchdowns)
        if st is not None:  # the next basic pattern, its agent
            assert st.agent is not None  # load_stages(agents=True)
            self.agent, self.basic, stage = st.agent, st.basic, st.parameters
            self.get_logger().info(f"touch-down {self.touchdowns}: basic pattern {st.name}")
        action = self.agent.decide(self.agent.error_state(theta, theta_dot))
        name, value = frontal_parameter(self.basic, self.strategy, action)
        self.decisions += 1
        self.last_action = action
        self.link.publish_action(action)
        self.sender.send({**stage, name: value})  # one call: the pattern and the action together

    def _publish_diagnostics(self) -> None:
        values = {"decisions": self.decisions, "refused_changes": self.sender.refused,
                  "rejected_events": self.rejected_events, "events_without_state": self.events_without_state,
                  "last_action": f"{self.last_action:+.4f}", "learning": self.agent.learning,
                  "strategy": self.strategy, "policy": str(self.policy_path)}
        bad = self.rejected_events or self.events_without_state
        self.link.publish_diagnostics("tfs_balance_agent: decisions", values, warn=bool(bad))

    def save(self) -> None:
        if not self.save_on_exit:
            return
        self.agent.drop_pending()
        path = Path(self.save_on_exit)
        self.agent.save(path, {"saved_by": "tfs_balance_agent", "decisions": self.decisions,
                               "from_policy": str(self.policy_path)})
        self.get_logger().info(f"policy saved: {path}")


def main(argv: list[str] | None = None) -> int:
    return run_node("tfs_balance_agent", BalanceAgentNode, lambda n: [], argv=argv,
                    on_exit=lambda n: n.save())


if __name__ == "__main__":
    sys.exit(main())

"""/scenario_player: a scenario's time-tagged parameter changes, played on sim time (plumbing only).

Each change goes through the target node's standard set_parameters service,
as ``tfs param set`` does; a refused change is logged with its reason.
Parameter ``changes_yaml``: a YAML list of {t_s, node, name, value}, t_s in
sim time since the run's first /clock.
"""

from __future__ import annotations

import sys
from typing import Any

import yaml
from rclpy.node import Node
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import QoSProfile
from rosgraph_msgs.msg import Clock

from mujoco_bridge.core.param_spec import ParamSpec
from mujoco_bridge.core.scenario import ParameterChange
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.ros_params import declare_params
from mujoco_bridge.state_msgs import stamp_ns

PLAYER_PARAMS = (ParamSpec("changes_yaml", "{changes: []}", "the changes: YAML {changes: [{t_s, node, name, value}]}",
                           read_only=True),)


def parse_changes(text: str) -> list[ParameterChange]:
    """ValueError on a malformed list (the launcher validated the scenario already)."""
    data = yaml.safe_load(text) or []
    if isinstance(data, dict):
        data = data.get("changes", [])
    if not isinstance(data, list):
        raise ValueError("changes_yaml must be a YAML list (or {changes: [...]})")
    out = [ParameterChange(float(c["t_s"]), str(c["node"]), str(c["name"]), c["value"]) for c in data]
    return sorted(out, key=lambda c: c.t_s)


def changes_yaml(changes: tuple[ParameterChange, ...]) -> str:
    """One line of YAML; a mapping, so ``-p`` keeps it a string parameter rather than a list."""
    items = [{"t_s": c.t_s, "node": c.node, "name": c.name, "value": c.value} for c in changes]
    return yaml.safe_dump({"changes": items}, default_flow_style=True, width=10_000).strip()


class ScenarioPlayer(Node):
    def __init__(self) -> None:
        super().__init__("scenario_player")
        p = declare_params(self, PLAYER_PARAMS)
        self.pending = parse_changes(p["changes_yaml"])
        self.param_clients: dict[str, AsyncParameterClient] = {}
        self.start_ns: int | None = None
        self.hot_subscriptions = [self.create_subscription(Clock, "/clock", self._on_clock, QoSProfile(depth=10))]

    def _client(self, node: str) -> AsyncParameterClient:
        if node not in self.param_clients:
            self.param_clients[node] = AsyncParameterClient(self, node)
        return self.param_clients[node]

    def _on_clock(self, msg: Clock) -> None:
        now = stamp_ns(msg.clock)
        if self.start_ns is None:
            self.start_ns = now
        t = (now - self.start_ns) * 1e-9
        while self.pending and self.pending[0].t_s <= t:
            c = self.pending.pop(0)
            # The current value first: a whole number meant for a double parameter is sent as one.
            future = self._client(c.node).get_parameters([c.name])
            future.add_done_callback(lambda f, c=c, t=t: self._set(f, c, t))

    def _set(self, future: Any, c: ParameterChange, t: float) -> None:
        values = future.result().values if future.result() else []
        current = parameter_value_to_python(values[0]) if values else None
        value = float(c.value) if isinstance(current, float) and isinstance(c.value, int) else c.value
        done = self._client(c.node).set_parameters([Parameter(c.name, value=value)])
        done.add_done_callback(lambda f, c=c, t=t: self._on_result(f, c, t))

    def _on_result(self, future: Any, c: ParameterChange, t: float) -> None:
        result = future.result()
        ok = bool(result and result.results and result.results[0].successful)
        reason = "" if ok or not result or not result.results else f": {result.results[0].reason}"
        self.get_logger().info(f"t {t:.3f} s: {c.node} {c.name} = {c.value} {'set' if ok else 'refused'}{reason}")


def main(argv: list[str] | None = None) -> int:
    return run_node("scenario_player", ScenarioPlayer, lambda n: n.hot_subscriptions, argv=argv)


if __name__ == "__main__":
    sys.exit(main())

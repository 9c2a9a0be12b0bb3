"""Fuzzed set_parameters on /tfs_controller and /tfs_supervisor, in-process (issue 16).

``node.set_parameters`` runs the descriptor checks and on-set callback that the
node's ``~/set_parameters`` service runs. An accepted gain reaches the control
law, a refusal carries a reason and keeps the old value, and the controller
still answers a tick afterwards.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
import rclpy
from fuzz_support import FUZZ, check_set, hostile_values, param_changes
from hypothesis import given
from hypothesis import strategies as st

from mujoco_bridge.core.param_spec import ParamSpec
from tfs_controller.controller_node import ControllerNode
from tfs_controller.controller_params import CONTROLLER_PARAMS, GAIN_PARAMS
from tfs_controller.supervisor_node import SUPERVISOR_NODE_PARAMS, SupervisorNode

SPECS = {s.name: s for s in (*CONTROLLER_PARAMS, *GAIN_PARAMS, *SUPERVISOR_NODE_PARAMS)}


def spec_rule(name: str, value: Any) -> str | None:
    spec = SPECS.get(name)
    return None if spec is None else spec.check(value)


@pytest.fixture(scope="module")
def nodes() -> Iterator[dict[str, Any]]:
    rclpy.init(args=["--ros-args", "-p", "mode:=walk"])
    made = {"controller": ControllerNode(), "supervisor": SupervisorNode()}
    try:
        yield made
    finally:
        for n in made.values():
            n.destroy_node()
        rclpy.try_shutdown()


@FUZZ
@given(changes=param_changes([*SPECS.keys() - {s.name for s in SUPERVISOR_NODE_PARAMS}, "robot", "mode",
                              "use_sim_time"]), atomically=st.booleans())
def test_controller_parameters_survive_hostile_values(nodes: dict[str, Any], changes: list[tuple[str, Any]],
                                                      atomically: bool) -> None:
    node: ControllerNode = nodes["controller"]
    check_set(node, changes, atomically, spec_rule)
    # The control law holds exactly the accepted gains.
    gains = node.controller.gains.to_dict()
    for spec in GAIN_PARAMS:
        assert gains[spec.name] == node.get_parameter(spec.name).value, spec.name
    node._publish_diagnostics()


@FUZZ
@given(changes=param_changes([s.name for s in SUPERVISOR_NODE_PARAMS] + ["use_sim_time"]), atomically=st.booleans())
def test_supervisor_parameters_survive_hostile_values(nodes: dict[str, Any], changes: list[tuple[str, Any]],
                                                      atomically: bool) -> None:
    node: SupervisorNode = nodes["supervisor"]
    check_set(node, changes, atomically, spec_rule)
    params = node.supervisor.params
    for name in ("step_scale_at", "fixed_steps", "phase_shift", "slope_adaptation"):
        assert params[name] == node.get_parameter(name).value, name


@FUZZ
@given(spec=st.sampled_from([*CONTROLLER_PARAMS, *GAIN_PARAMS, *SUPERVISOR_NODE_PARAMS]), value=hostile_values())
def test_controller_param_specs_refuse_with_a_reason(spec: ParamSpec, value: Any) -> None:
    reason = spec.check(value)
    if reason is None:
        assert spec.low is None or value >= spec.low
        assert spec.high is None or value <= spec.high
    else:
        assert spec.name in reason and "\n" not in reason


def test_controller_still_answers_a_tick_after_the_fuzz(nodes: dict[str, Any]) -> None:
    node: ControllerNode = nodes["controller"]
    tau = node.controller.torques(np.zeros(6), np.zeros(6), (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0),
                                  np.ones(8, dtype=bool), 0.001)
    assert np.all(np.isfinite(tau))


def test_a_planar_controller_refuses_a_heading_gain_with_a_reason(nodes: dict[str, Any]) -> None:
    from rclpy.parameter import Parameter

    node: ControllerNode = nodes["controller"]  # nusbip: no hip yaw joints
    (refused,) = node.set_parameters([Parameter("heading_gain", value=0.5)])
    assert not refused.successful and "planar" in refused.reason
    assert node.get_parameter("heading_gain").value == 0.0
    (accepted,) = node.set_parameters([Parameter("heading_gain", value=0.0)])
    assert accepted.successful


def test_a_3d_controller_takes_a_heading_gain_while_it_walks() -> None:
    from rclpy.parameter import Parameter

    node = ControllerNode(cli_args=["--ros-args", "-p", "robot:=hoap1", "-p", "heading_gain:=0.25"],
                          use_global_arguments=False)
    try:
        assert node.controller.heading_gain == 0.25  # type: ignore[attr-defined]
        (ok,) = node.set_parameters([Parameter("heading_gain", value=0.5)])
        assert ok.successful and node.controller.heading_gain == 0.5  # type: ignore[attr-defined]
        (bad,) = node.set_parameters([Parameter("heading_gain", value=1.5)])
        assert not bad.successful and node.controller.heading_gain == 0.5  # type: ignore[attr-defined]
    finally:
        node.destroy_node()

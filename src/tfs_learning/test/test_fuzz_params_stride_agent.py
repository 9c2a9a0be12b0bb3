"""Fuzzed set_parameters on /tfs_stride_agent, in-process (issue 13): a refusal carries a reason and
keeps the old value; a policy is taken only if it loads; malformed gait events are dropped and
counted; a touch-down with its stride state is one decision."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fuzz_support import FUZZ, check_set, param_changes, running_node
from hypothesis import given
from hypothesis import strategies as st
from sensor_msgs.msg import JointState

from mujoco_bridge.core.robot import load_robot
from tfs_controller import gait_event_msg
from tfs_controller.core.stride_state import StepSummary, StrideState
from tfs_controller.core.supervisor import GaitEvent
from tfs_learning.core.stride_agent import StrideAgent, StrideAgentConfig
from tfs_learning.stride_agent_node import STRIDE_AGENT_PARAMS, StrideAgentNode
from tfs_learning.stride_runner import load_stride_policy

SPECS = {s.name: s for s in STRIDE_AGENT_PARAMS}
ROBOT = load_robot("nusbip")


@pytest.fixture(scope="module")
def policy(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("policy") / "p.npz"
    StrideAgent(StrideAgentConfig(layers=8, table_size=1 << 12), ROBOT, 4.36, 0.3).save(path, {"pattern": "x_sym"})
    return path


@pytest.fixture(scope="module")
def node(policy: Path) -> Iterator[StrideAgentNode]:
    yield from running_node(StrideAgentNode, ["--ros-args", "-p", f"policy:={policy}"])


def _valid(name: str, value: Any) -> str | None:
    if name not in SPECS:
        return None
    reason = SPECS[name].check(value)
    if reason is None and name == "policy":
        try:
            load_stride_policy(value or None, ROBOT, "x_sym")
        except ValueError as err:
            return str(err)
    return reason


@FUZZ
@given(changes=param_changes([*SPECS, "use_sim_time"]), atomically=st.booleans())
def test_agent_parameters_survive_hostile_values(node: StrideAgentNode, changes: list[tuple[str, Any]],
                                                 atomically: bool) -> None:
    check_set(node, changes, atomically, _valid)
    assert node.agent.learning == node.get_parameter("learn").value
    assert node.save_on_exit == node.get_parameter("save_on_exit").value
    assert str(node.policy_path) == node.get_parameter("policy").value
    node._publish_diagnostics()


def test_a_malformed_gait_event_is_dropped_and_counted(node: StrideAgentNode) -> None:
    before = node.events.rejected
    node._on_event(JointState(name=["nonsense"], position=[1.0]))
    assert node.events.rejected == before + 1


def test_a_touchdown_with_its_stride_state_is_one_decision(node: StrideAgentNode) -> None:
    node.omega_now = 4.36  # as /tfs_pattern would have set it
    stride = StrideState(-0.1, 0.5, -25.0, StepSummary(0.01, 250.0, 0.001, 700))
    before, without = node.decisions, node.events_without_state
    node._on_event(gait_event_msg.to_msg(GaitEvent("touchdown", 0.5, 0, (0.0,) * 6, 0.0, 0.0, 0.7, stride=stride)))
    node._on_event(gait_event_msg.to_msg(GaitEvent("midstance", 0.7, 0, (0.0,) * 6, 0.0, 0.2)))
    node._on_event(gait_event_msg.to_msg(GaitEvent("touchdown", 1.2, 1, (0.0,) * 6, 0.0, 0.0, 0.7)))
    assert node.decisions == before + 1 and node.events_without_state == without + 1
    assert 2.9 <= node.last_omega <= 7.0  # table 5.2's action set

"""Fuzzed set_parameters on /tfs_balance_agent, in-process (issues 14, 16): a refusal carries a
reason and keeps the old value; ``learn`` is what the agent does; malformed gait events are
dropped and counted."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from fuzz_support import FUZZ, check_set, param_changes, running_node
from hypothesis import given
from hypothesis import strategies as st
from sensor_msgs.msg import JointState

from tfs_learning.balance_agent_node import BALANCE_AGENT_PARAMS, BalanceAgentNode

SPECS = {s.name: s for s in BALANCE_AGENT_PARAMS}


@pytest.fixture(scope="module")
def node() -> Iterator[BalanceAgentNode]:
    yield from running_node(BalanceAgentNode, [])  # hoap1, hoap1_c1_shifted, the shipped policy


@FUZZ
@given(changes=param_changes([*SPECS, "use_sim_time"]), atomically=st.booleans())
def test_agent_parameters_survive_hostile_values(node: BalanceAgentNode, changes: list[tuple[str, Any]],
                                                 atomically: bool) -> None:
    check_set(node, changes, atomically, lambda name, value: SPECS[name].check(value) if name in SPECS else None)
    assert node.agent.learning == node.get_parameter("learn").value
    assert node.save_on_exit == node.get_parameter("save_on_exit").value
    node._publish_diagnostics()


def test_a_malformed_gait_event_is_dropped_and_counted(node: BalanceAgentNode) -> None:
    before = node.rejected_events
    node._on_event(JointState(name=["nonsense"], position=[1.0]))
    assert node.rejected_events == before + 1 and node.decisions == 0


def test_a_touchdown_with_its_rolling_state_is_one_decision(node: BalanceAgentNode) -> None:
    from tfs_controller import gait_event_msg
    from tfs_controller.core.supervisor import GaitEvent

    event = GaitEvent("touchdown", 0.5, 0, (0.0,) * 6, 0.0, 0.0, 0.5, None, -0.08, 0.4)
    before = node.decisions
    node._on_event(gait_event_msg.to_msg(event, is_3d=True))
    node._on_event(gait_event_msg.to_msg(GaitEvent("midstance", 0.7, 0, (0.0,) * 6, 0.0, 0.2), is_3d=True))
    assert node.decisions == before + 1
    assert -0.02 - 1e-12 <= node.last_action <= 0.02 + 1e-12  # d c1 of table 6.2

"""Fuzzed set_parameters on /mujoco_bridge, /recorder and /scenario_player, in-process (issue 16).

Each node is a real rclpy node; ``node.set_parameters`` runs the same descriptor
checks and on-set callback as its ``~/set_parameters`` service. The contract: an
accepted value is stored and valid, a refusal carries a reason and keeps the old
value, and the node goes on working (a tick, a discovery poll, diagnostics).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
import rclpy
from fuzz_support import FUZZ, check_set, hostile_values, param_changes
from hypothesis import given
from hypothesis import strategies as st

from mujoco_bridge.bridge_node import BridgeNode
from mujoco_bridge.bridge_params import BRIDGE_PARAMS
from mujoco_bridge.core.param_spec import ParamSpec
from mujoco_bridge.recorder_node import Recorder, check_flush_period
from mujoco_bridge.scenario_player_node import PLAYER_PARAMS, ScenarioPlayer

SPECS = {s.name: s for s in (*BRIDGE_PARAMS, *PLAYER_PARAMS)}


def spec_rule(name: str, value: Any) -> str | None:
    spec = SPECS.get(name)
    return None if spec is None else spec.check(value)


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Any]]:
    bag = tmp_path_factory.mktemp("fuzz") / "bag"
    rclpy.init(args=["--ros-args", "-p", f"bag_dir:={bag}", "-p", "wait_for_node:=''"])
    made = {"bridge": BridgeNode(), "recorder": Recorder(), "player": ScenarioPlayer()}
    try:
        yield made
    finally:
        made["recorder"].close()
        for n in made.values():
            n.destroy_node()
        rclpy.try_shutdown()


@FUZZ
@given(changes=param_changes([*(s.name for s in BRIDGE_PARAMS), "initial_qpos", "initial_qvel", "use_sim_time"]),
       atomically=st.booleans())
def test_bridge_parameters_survive_hostile_values(nodes: dict[str, Any], changes: list[tuple[str, Any]],
                                                  atomically: bool) -> None:
    bridge: BridgeNode = nodes["bridge"]
    check_set(bridge, changes, atomically, spec_rule)
    # The node's own copies follow the accepted values only.
    assert bridge.duration_s == bridge.get_parameter("duration_s").value
    assert bridge.deadline_s == bridge.get_parameter("lockstep_deadline_s").value
    assert bridge.gt_decimation == bridge.get_parameter("ground_truth_decimation").value
    # Still working: a state tick, the tick timer and diagnostics.
    bridge.publish_state()
    bridge._on_timer()
    bridge._publish_diagnostics()


@FUZZ
@given(changes=param_changes(["bag_dir", "scenario", "topics", "flush_period_s", "use_sim_time"]),
       atomically=st.booleans())
def test_recorder_parameters_survive_hostile_values(nodes: dict[str, Any], changes: list[tuple[str, Any]],
                                                    atomically: bool) -> None:
    rec: Recorder = nodes["recorder"]
    check_set(rec, changes, atomically,
              lambda name, value: check_flush_period(value) if name == "flush_period_s" else None)
    assert rec.writer is not None
    assert rec.writer.flush_period_ns == int(rec.get_parameter("flush_period_s").value * 1e9)
    rec._poll()


@FUZZ
@given(changes=param_changes(["changes_yaml", "use_sim_time"]), atomically=st.booleans())
def test_scenario_player_parameters_survive_hostile_values(nodes: dict[str, Any], changes: list[tuple[str, Any]],
                                                           atomically: bool) -> None:
    player: ScenarioPlayer = nodes["player"]
    check_set(player, changes, atomically, spec_rule)
    assert player.get_parameter("changes_yaml").value == "{changes: []}"  # read-only: never changes


@FUZZ
@given(spec=st.sampled_from([*BRIDGE_PARAMS, *PLAYER_PARAMS]), value=hostile_values())
def test_param_spec_check_refuses_with_a_reason_and_passes_only_valid_values(spec: ParamSpec, value: Any) -> None:
    reason = spec.check(value)
    if reason is None:
        assert type(value) is type(spec.default) or (isinstance(spec.default, float) and type(value) is int)
        if isinstance(value, int | float):
            assert math.isfinite(value)
            assert spec.low is None or value >= spec.low
            assert spec.high is None or value <= spec.high
        if spec.choices:
            assert value in spec.choices
    else:
        assert spec.name in reason and "\n" not in reason and len(reason) < 400


@FUZZ
@given(value=hostile_values())
def test_flush_period_check_refuses_with_a_reason(value: Any) -> None:
    reason = check_flush_period(value)
    if reason is None:
        assert isinstance(value, float | int) and not isinstance(value, bool) and 0.0 < value <= 1.0
    else:
        assert "flush_period_s" in reason


def test_bridge_still_steps_after_the_fuzz(nodes: dict[str, Any]) -> None:
    bridge: BridgeNode = nodes["bridge"]
    tick = bridge.sim.tick
    bridge._advance(np.zeros(6))
    assert bridge.sim.tick == tick + 1

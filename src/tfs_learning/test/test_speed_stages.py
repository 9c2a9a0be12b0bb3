"""Variable-speed 3D walking (thesis 6.4, 7.3): the balance hook's switch to the next basic pattern."""

from __future__ import annotations

import pytest

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.scenario import SpeedStage
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import Episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_learning.balance_runner import BalanceAgentHook, Stage, load_stages
from tfs_pattern_gen.core.pattern_file import load_pattern


def test_the_next_basic_pattern_takes_over_at_its_touch_down() -> None:
    robot, pf = load_robot("hoap1"), load_pattern("hoap1_c1_shifted")
    slow = pf.pattern.with_changes(omega_h_rad_s=5.42)
    shifted = pf.frontal.with_c1(pf.frontal.halves[0] + 0.01)
    hook = BalanceAgentHook(None, pf.frontal, robot, "c1", [Stage(3, "slow", slow, shifted)], name=pf.name)
    ep = Episode(robot, parse_terrain("flat"), pf.pattern, 0.3, 3.0, gains=None, frontal=pf.frontal,
                 lateral=LateralStart.from_pattern_meta(pf.meta), tick_hook=hook, heading_gain=0.5)
    omegas = []
    while ep.tick():
        omegas.append((ep.ctrl.support.touchdowns, ep.ctrl.pattern.omega_h_rad_s))
    ep.close()
    assert {w for n, w in omegas if n < 3} == {pf.pattern.omega_h_rad_s}
    assert {w for n, w in omegas if n >= 3} == {5.42}
    assert [(n, name) for _, n, name in hook.log.stage_starts] == [(3, "slow")]
    assert hook.log.t_s[2] == hook.log.stage_starts[0][0]  # at the touch-down itself
    assert ep.ctrl.frontal == shifted  # type: ignore[attr-defined]
    assert hook.log.stage[:4] == ["hoap1_c1_shifted", "hoap1_c1_shifted", "slow", "slow"]


def test_a_stage_of_another_strategy_or_without_a_policy_is_refused() -> None:
    with pytest.raises(ValueError, match="pattern hoap1_damping is for strategy phi, the walk's is c1"):
        load_stages("hoap1", "c1", [SpeedStage(6, "hoap1_damping")], agents=False)
    with pytest.raises(ValueError, match="no shipped balance policy for robot hoap1, pattern hoap1_basic"):
        load_stages("hoap1", "c1", [SpeedStage(6, "hoap1_basic")], agents=True)
    assert load_stages("hoap1", "c1", [SpeedStage(6, "hoap1_basic")], agents=False)[0].agent is None

"""The frontal balance agent's core (thesis 6.3.1, 7.2): action sets, eq 6.12-6.13, c1 moves, files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tfs_learning.balance_runner import with_c1_offset
from tfs_learning.core.balance_agent import BalanceAgent, BalanceAgentConfig, dynamics_error, step_reward
from tfs_pattern_gen.core.frontal import FrontalPattern

BASIC = FrontalPattern((0.2298, 0.0, 0.0, 0.0, 0.0), halves=(-0.0229, 0.4788, 0.2206))


def _agent(strategy: str = "c1", seed: int = 0) -> BalanceAgent:
    config = BalanceAgentConfig.for_strategy(strategy)
    return BalanceAgent(BalanceAgentConfig(**{**vars(config), "layers": 8, "table_size": 1 << 12}),
                        "hoap1", "hoap1_basic", (0.0, 0.9), seed)


def test_action_sets_are_tables_6_2_and_7_1() -> None:
    c1 = BalanceAgentConfig.for_strategy("c1").actions()
    phi = BalanceAgentConfig.for_strategy("phi").actions()
    assert c1.size == 41 and c1[0] == pytest.approx(-0.02) and c1[-1] == pytest.approx(0.02)
    assert phi.size == 101 and phi[0] == pytest.approx(-0.05) and 0.0 in phi


def test_reward_is_minus_e_inside_the_bounds_and_r_f_outside() -> None:
    c = BalanceAgentConfig(bound_theta_rad=0.01, bound_theta_dot_rad_s=0.2, r1=2.5, fail_reward=-5.0)
    assert dynamics_error(c, 0.005, 0.1) == pytest.approx(0.005 ** 2 + 2.5 * 0.1 ** 2)  # eq 6.12
    assert step_reward(c, 0.005, 0.1) == pytest.approx(-(0.005 ** 2 + 2.5 * 0.1 ** 2))  # eq 6.13
    assert step_reward(c, 0.02, 0.0) == -5.0 and step_reward(c, 0.0, -0.3) == -5.0


@pytest.mark.parametrize("bad", [{"strategy": "pid"}, {"r1": 0.0}, {"fail_reward": 1.0}, {"alpha": float("nan")}])
def test_bad_configs_are_refused_with_the_field(bad: dict) -> None:
    with pytest.raises(ValueError, match=next(iter(bad)) if "strategy" not in bad else "strategy"):
        BalanceAgentConfig(**bad)


@given(st.floats(-0.02, 0.02))
def test_a_c1_move_keeps_the_second_half_and_continuity(d_c1: float) -> None:
    moved = with_c1_offset(BASIC, d_c1)
    period = 0.45
    assert moved.halves[0] == pytest.approx(BASIC.halves[0] + d_c1)
    assert moved.halves[2] == BASIC.halves[2] and moved.r2 == pytest.approx(BASIC.r2)  # c2, R2 kept
    half = moved.sample_at(0.5 * period, period)[0]
    assert half == pytest.approx(BASIC.sample_at(0.5 * period, period)[0], abs=1e-12)  # eq 6.11 continuity
    assert moved.sample_at(0.0, period)[0] == pytest.approx(BASIC.halves[0] + d_c1)


def test_learning_moves_q_toward_the_reward_and_a_fall_lowers_it_more() -> None:
    agent = _agent()
    s = np.array([0.0, 0.0])
    a = agent.decide(s)
    i = int(np.argmin(np.abs(agent.actions - a)))
    agent.learn(np.array([0.01, 0.1]), fell=False)
    after = agent.learner.q_values(s)[i]
    assert after == pytest.approx(0.25 * -(0.01 ** 2 + 2.5 * 0.1 ** 2), rel=1e-6)  # alpha (r - 0), gamma 0
    a = agent.decide(s)  # another untried action, still at 0
    j = int(np.argmin(np.abs(agent.actions - a)))
    agent.learn(None, fell=True)
    assert agent.learner.q_values(s)[j] < after


def test_untried_actions_are_tried_first() -> None:
    agent = _agent()
    s = np.array([0.0, 0.0])
    tried = set()
    for _ in range(6):
        tried.add(agent.decide(s))
        agent.learn(np.array([0.0, 0.3]), fell=False)
    assert len(tried) == 6  # every decision went to an action still at the optimistic 0


def test_a_policy_round_trips_and_is_refused_for_another_robot_or_strategy(tmp_path: Path) -> None:
    agent = _agent(seed=3)
    agent.decide(np.array([0.01, -0.1]))
    agent.learn(np.array([0.0, 0.2]), fell=False)
    path = tmp_path / "p.npz"
    agent.save(path, {"command": "test"})
    back = BalanceAgent.load(path, "hoap1", "c1")
    assert np.array_equal(back.learner.q.weights, agent.learner.q.weights) and back.target == agent.target
    assert not back.learning
    with pytest.raises(ValueError, match="made for robot 'hoap1', not 'nusbip3d'"):
        BalanceAgent.load(path, "nusbip3d")
    with pytest.raises(ValueError, match="learnt strategy 'c1', not 'phi'"):
        BalanceAgent.load(path, "hoap1", "phi")
    with pytest.raises(ValueError, match="cannot read it"):
        BalanceAgent.load(tmp_path / "missing.npz", "hoap1")


def test_a_learning_off_agent_keeps_to_what_it_knows() -> None:
    agent = _agent()
    s = np.array([0.0, 0.0])
    assert agent.learner.trained_fraction(s).max() == 0.0
    tried = agent.decide(s)
    agent.learn(np.array([0.0, 0.1]), fell=False)  # Q(s, tried) now below the untried actions' 0
    frac = agent.learner.trained_fraction(s)
    assert frac[int(np.argmin(np.abs(agent.actions - tried)))] == 1.0 and frac.min() == 0.0
    agent.learning = False
    chosen = int(np.argmin(np.abs(agent.actions - agent.decide(s))))
    assert frac[chosen] >= 0.5  # a known action (or a neighbour sharing its fields), not an untried one
    far = np.array([5.0, 50.0])  # a state no update has reached: the basic pattern's action
    assert agent.decide(far) == 0.0


def _agent_with_rule(off_rule: str) -> BalanceAgent:
    config = BalanceAgentConfig.for_strategy("phi")
    return BalanceAgent(BalanceAgentConfig(**{**vars(config), "layers": 8, "table_size": 1 << 12,
                                              "off_rule": off_rule}), "hoap1", "hoap1_damping", (0.0, 0.9), 0)


def _teach(agent: BalanceAgent, state: np.ndarray, action: float, reward_state: tuple[float, float]) -> None:
    """One learning-on update of Q(state, action) toward the reward of ``reward_state``."""
    agent.learner.update(state, int(np.argmin(np.abs(agent.actions - action))),
                         -(reward_state[0] ** 2 + 2.5 * reward_state[1] ** 2), None, failed=True)


def test_basic_unless_better_keeps_the_basic_action_until_it_is_known_and_beaten() -> None:
    s = np.array([0.0, 0.0])
    best_known, keep_basic = _agent_with_rule("best_known"), _agent_with_rule("basic_unless_better")
    for agent in (best_known, keep_basic):
        for _ in range(20):
            _teach(agent, s, 0.04, (0.0, 0.01))  # phi 0.04 known, paying about -0.00025
        agent.learning = False
    assert best_known.decide(s) == pytest.approx(0.04)  # the best it knows
    assert keep_basic.decide(s) == 0.0  # phi 0 was never tried here: nothing says 0.04 beats it
    for _ in range(20):
        _teach(keep_basic, s, 0.0, (0.0, 0.1))  # phi 0 now known, paying about -0.025: 0.04 pays more
    assert keep_basic.decide(s) == pytest.approx(0.04)
    with pytest.raises(ValueError, match="off_rule"):
        BalanceAgentConfig(off_rule="greedy")


def test_the_basic_action_is_the_basic_patterns_own_phi_and_a_policy_keeps_it(tmp_path: Path) -> None:
    config = BalanceAgentConfig.for_strategy("phi")
    agent = BalanceAgent(BalanceAgentConfig(**{**vars(config), "layers": 8, "table_size": 1 << 12}),
                         "hoap1", "hoap1_damping", (0.0, 0.9), 0, basic_action=0.02)
    agent.learning = False
    assert agent.decide(np.array([5.0, 50.0])) == pytest.approx(0.02)  # unknown state: the pattern's phi
    agent.save(tmp_path / "p.npz", {})
    loaded = BalanceAgent.load(tmp_path / "p.npz", "hoap1", "phi")
    assert loaded.decide(np.array([5.0, 50.0])) == pytest.approx(0.02)

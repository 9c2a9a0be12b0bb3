"""Q-learning with CMAC Q-factors (eq 3.41, fig. 3.5)."""

from __future__ import annotations

import numpy as np
import pytest

from tfs_learning.core.qlearning import QConfig, QLearner


def _chain_learner(seed: int = 0, initial_q: float = 2.0) -> QLearner:
    # A 1-D chain: states 0..4 (width 0.5: no generalisation between them), actions -1 / +1.
    return QLearner(QConfig(state_widths=(0.5,), action_width=1.0, actions=(-1.0, 1.0), gamma=0.9, alpha=0.5,
                            layers=4, table_size=1 << 12, initial_q=initial_q), seed=seed)


def _run_chain(agent: QLearner, episodes: int) -> list[int]:
    """Reward 1 on reaching state 4, failure (r_f = -1) on falling off below 0."""
    lengths = []
    for _ in range(episodes):
        s, steps = 1, 0
        while steps < 50:
            a, _ = agent.greedy([s])
            nxt = s + (1 if a == 1 else -1)
            steps += 1
            if nxt < 0:
                agent.update([s], a, -1.0, None, failed=True)
                break
            if nxt == 4:
                agent.update([s], a, 1.0, None)
                break
            agent.update([s], a, 0.0, [nxt])
            s = nxt
        lengths.append(steps)
    return lengths


def test_optimistic_values_explore_and_the_greedy_policy_learns_the_chain() -> None:
    agent = _chain_learner()
    lengths = _run_chain(agent, 60)
    assert lengths[-1] == 3  # 1 -> 2 -> 3 -> 4
    for s in (1, 2, 3):
        q = agent.q_values([s])
        assert q[1] > q[0]


def test_failure_update_has_no_bootstrap() -> None:
    agent = _chain_learner(initial_q=5.0)
    delta = agent.update([0], 0, -1.0, None, failed=True)
    assert delta == pytest.approx(-1.0 - 5.0)
    assert agent.q_values([0])[0] == pytest.approx(5.0 + 0.5 * delta)


def test_bootstrapped_update_is_eq_3_41() -> None:
    agent = _chain_learner(initial_q=1.0)
    q_next = agent.q_values([2]).max()
    delta = agent.update([1], 1, 0.25, [2])
    assert delta == pytest.approx(0.25 + 0.9 * q_next - 1.0)


def test_deterministic_for_a_seed() -> None:
    a, b = _chain_learner(seed=3), _chain_learner(seed=3)
    assert _run_chain(a, 20) == _run_chain(b, 20)
    assert np.array_equal(a.q.weights, b.q.weights)


def test_greedy_is_one_evaluation_over_the_action_set() -> None:
    agent = QLearner(QConfig(state_widths=(0.02, 0.1, 0.1), action_width=0.1,
                             actions=tuple(0.001 * n for n in range(2900, 7001)), layers=128))
    values = agent.q_values([0.01, 0.4, 0.0])
    assert values.shape == (4101,)
    i, q = agent.greedy([0.01, 0.4, 0.0])
    assert 0 <= i < 4101 and q == pytest.approx(values.max())

"""Q-learning with CMAC Q-factors (thesis 3.3.1, eq 3.41, fig. 3.5).

The CMAC's inputs are the state's and then the action's, each with its own receptive-field
width (table 5.2), so nearby actions generalise as nearby states do. Exploration is passive
(the thesis's "modified epsilon-greedy, epsilon = 0"): the Q-factors start optimistic
(``initial_q`` above any return the task can pay), so every untried action looks better than
a tried one until it is tried. Ties between equal greedy actions are broken by a seeded
generator, so a run is deterministic for its seed.

Updates (fig. 3.5):

- a transition to a non-terminal state: ``delta = r + gamma max_u Q(i', u) - Q(i, u)`` (eq 3.41);
- a failure (the robot fell): ``delta = r_f - Q(i, u)``, no bootstrap.

The CMAC's ``alpha`` is the step size of eq 3.41: the update moves Q(i, u) by ``alpha delta``.
The greedy action over the whole discrete action set is one vectorised CMAC evaluation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tfs_learning.core.cmac import Cmac, CmacConfig


@dataclass(frozen=True)
class QConfig:
    state_widths: tuple[float, ...]
    action_width: float
    actions: tuple[float, ...]  # the discrete action set, in action units
    gamma: float = 0.9
    alpha: float = 0.1
    layers: int = 128
    table_size: int = 1 << 18
    initial_q: float = 0.0  # optimistic: above any return the task pays

    def __post_init__(self) -> None:
        if not self.actions or not np.all(np.isfinite(self.actions)):
            raise ValueError("Q-learning: the action set must be a non-empty list of finite numbers")
        if not 0.0 <= self.gamma < 1.0:
            raise ValueError(f"Q-learning gamma {self.gamma}: must be in [0, 1)")


class QLearner:
    """CMAC Q-factors over (state, action) and the updates of the module docstring."""

    def __init__(self, config: QConfig, seed: int = 0) -> None:
        self.config = config
        self.actions = np.asarray(config.actions, dtype=np.float64)
        self.q = Cmac(CmacConfig(widths=(*config.state_widths, config.action_width), layers=config.layers,
                                 table_size=config.table_size, alpha=config.alpha,
                                 initial_output=config.initial_q))
        self.rng = np.random.default_rng(seed)
        self.updates = 0
        # When a list: every update is also appended here, (state, action index, reward, next
        # state or None, failed), so that a copy's learning can be replayed into this learner.
        self.journal: list[tuple[Any, int, float, Any, bool]] | None = None

    def _inputs(self, state: ArrayLike) -> NDArray[np.float64]:
        s = np.asarray(state, dtype=np.float64).reshape(-1)
        if s.size != len(self.config.state_widths):
            raise ValueError(f"state of {s.size} values: this learner takes {len(self.config.state_widths)}")
        return np.column_stack([np.broadcast_to(s, (self.actions.size, s.size)), self.actions])

    def q_values(self, state: ArrayLike) -> NDArray[np.float64]:
        """Q(state, u) for every action u of the set, in action-set order."""
        return self.q.predict(self._inputs(state))

    def trained_fraction(self, state: ArrayLike) -> NDArray[np.float64]:
        """For every action of the set, how much of Q(state, u)'s CMAC fields experience has reached."""
        return self.q.trained_fraction(self._inputs(state))

    def greedy(self, state: ArrayLike) -> tuple[int, float]:
        """(index into the action set, its Q) of a best action; ties broken by the seeded generator."""
        values = self.q_values(state)
        best = np.flatnonzero(values >= values.max() - 1e-12)
        i = int(best[0] if best.size == 1 else self.rng.choice(best))
        return i, float(values[i])

    def update(self, state: ArrayLike, action_index: int, reward: float,
               next_state: ArrayLike | None, failed: bool = False) -> float:
        """One update of fig. 3.5; ``failed`` (or ``next_state`` None): terminal, no bootstrap.
        Returns delta."""
        if failed or next_state is None:
            target = reward
        else:
            target = reward + self.config.gamma * float(self.q_values(next_state).max())
        x = np.append(np.asarray(state, dtype=np.float64).reshape(-1), self.actions[action_index])
        before = float(self.q.update(x, target)[0])
        self.updates += 1
        if self.journal is not None:
            self.journal.append((np.array(state, dtype=np.float64), int(action_index), float(reward),
                                 None if next_state is None else np.array(next_state, dtype=np.float64), failed))
        return target - before

    def replay(self, journal: list[tuple[Any, int, float, Any, bool]]) -> None:
        """Apply another learner's journal, in its order: the same updates on the same weights
        give the same weights, so a trial learnt on a copy and replayed here equals one learnt here."""
        for state, index, reward, next_state, failed in journal:
            self.update(state, index, reward, next_state, failed)

"""The pre-learning boundary search of thesis 6.3.1: an exhaustive action search, step by step.

"Before reinforcement learning is executed, a pre-learning process is conducted to obtain some
heuristics of the boundaries of the dynamics ... based on an exhaustive searching for action c1
for each step ... Once the boundary is satisfied, the robot will just proceed to the next step.
After obtaining a suitable number of successful and failed walking experience (say 50 states),
the rolling position and velocity boundaries can be roughly sketched."

Here: at each touch-down the episode (its hook, an agent-less ``BalanceAgentHook``, reading
the state) is copied once per action of the set, each copy walks one
step with it, and the copy whose next touch-down state has the least E (eq 6.12) is walked on;
a state from which no action reaches the next touch-down is a failure and the walk restarts
from the touch-down start with the next-best choice at the first decision. The bounds are the
largest |d theta| and |d theta_dot| among the states from which the search walked on for at
least three more steps.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import Episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_learning.balance_runner import BalanceAgentHook, frontal_for_action
from tfs_learning.core.balance_agent import BalanceAgentConfig, dynamics_error
from tfs_pattern_gen.core.tfs import TfsPattern


@dataclass
class PrelearnState:
    d_theta_rad: float
    d_theta_dot_rad_s: float
    walked_on: bool  # some action reached the next touch-down
    best_action: float | None
    surviving_actions: int
    walk: int = 0  # which walk of the search (a failure restarts it)
    steps_after: int = 0  # states the same walk reached after this one


@dataclass
class PrelearnResult:
    states: list[PrelearnState] = field(default_factory=list)
    restarts: int = 0

    def bounds(self, lead: int = 3) -> tuple[float, float]:
        """Largest |d theta|, |d theta_dot| over the states the search walked at least ``lead``
        more steps from (one step survived is not yet balance: a fall takes one or two)."""
        ok = [s for s in self.states if s.walked_on and s.steps_after >= lead]
        if not ok:
            return math.nan, math.nan
        return max(abs(s.d_theta_rad) for s in ok), max(abs(s.d_theta_dot_rad_s) for s in ok)


def _next_touchdown(ep: Episode) -> tuple[float, float] | None:
    """Walk to the next touch-down; the rolling state the agent reads there (the episode's
    ``BalanceAgentHook`` without an agent logs it; None: it fell)."""
    n = ep.ctrl.support.touchdowns
    while ep.tick():
        if ep.ctrl.support.touchdowns != n:
            log = ep.tick_hook.log  # type: ignore[union-attr]
            return log.theta_rad[-1], log.theta_dot_rad_s[-1]
    return None


def prelearn(robot: RobotSpec, pattern: TfsPattern, basic: Any, config: BalanceAgentConfig,
             target: tuple[float, float], v0: float, lateral: LateralStart | None = None, states: int = 50,
             progress: Callable[[PrelearnState], None] = lambda s: None,
             heading_gain: float = 0.0) -> PrelearnResult:
    """The search of the module docstring, until ``states`` touch-down states are collected."""
    actions = config.actions()
    period = math.pi / pattern.omega_h_rad_s
    out = PrelearnResult()
    while len(out.states) < states:
        ep = Episode(robot, parse_terrain("flat"), pattern, v0, 4.0 * period * (states + 2), frontal=basic,
                     lateral=lateral, tick_hook=BalanceAgentHook(None, basic, robot, config.strategy),
                     heading_gain=heading_gain)
        first = True
        try:
            now = _next_touchdown(ep)
            while now is not None and len(out.states) < states:
                d = (now[0] - target[0], now[1] - target[1])
                ranked: list[tuple[float, float, Episode, tuple[float, float]]] = []
                for a in actions:
                    trial = copy.deepcopy(ep)
                    trial.ctrl.set_frontal(frontal_for_action(basic, config.strategy, float(a)))  # type: ignore[attr-defined]
                    nxt = _next_touchdown(trial)
                    if nxt is None:
                        continue
                    e = dynamics_error(config, nxt[0] - target[0], nxt[1] - target[1])
                    ranked.append((e, float(a), trial, nxt))
                ranked.sort(key=lambda r: r[0])
                alive = len(ranked)
                # A restart takes the next-ranked action at its first decision, so it walks elsewhere.
                best = ranked[min(out.restarts, alive - 1) if first else 0] if ranked else None
                first = False
                state = PrelearnState(d[0], d[1], best is not None, None if best is None else best[1], alive,
                                      out.restarts)
                for earlier in out.states:
                    if earlier.walk == out.restarts:
                        earlier.steps_after += 1
                out.states.append(state)
                progress(state)
                if best is None:
                    break
                ep, now = best[2], best[3]
        finally:
            ep.close()
        if len(out.states) < states:
            out.restarts += 1
            if out.restarts > states:
                break
    return out

"""Training of a frontal balance agent (thesis 6.3.1 fig. 6.7, 7.2 fig. 7.2).

A trial walks the 3D robot from the touch-down start with the basic pattern, the agent choosing
the frontal parameter at every touch-down and learning online, until it falls or reaches
``target_steps``. Learning is accumulative: one agent over all trials. Training stops at the
first trial that reaches the target (the thesis's "the experiment was terminated when the target
of 50 steps of stable walking was achieved") or after ``trials``.

Deterministic for a seed: the trials start from the same state, the episodes have no
randomness, and the only random choice, the tie-break between equally valued actions, comes
from the learner's generator seeded with ``seed``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from mujoco_bridge.core.robot import RobotSpec
from tfs_controller.initial_state_3d import LateralStart
from tfs_learning.balance_runner import TARGET_STEPS, BalanceLog, run_balance_trial
from tfs_learning.core.balance_agent import BalanceAgent
from tfs_pattern_gen.core.tfs import TfsPattern


@dataclass
class BalanceTrialRecord:
    trial: int
    steps: int
    time_walked_s: float
    fell: bool
    fall_reason: str | None
    wall_s: float


@dataclass
class BalanceTrainingRun:
    trials: list[BalanceTrialRecord] = field(default_factory=list)
    trials_to_target: int | None = None
    wall_time_s: float = 0.0
    decisions: list[tuple[float, float, float]] = field(default_factory=list)  # (action, P0 m, v_y m/s)

    @property
    def best_steps(self) -> int:
        return max((t.steps for t in self.trials), default=0)

    def to_dict(self) -> dict[str, Any]:
        return {"trials": len(self.trials), "trials_to_target": self.trials_to_target,
                "best_steps": self.best_steps, "wall_time_s": round(self.wall_time_s, 1),
                "history": [vars(t) for t in self.trials]}


def _decisions(log: BalanceLog) -> list[tuple[float, float, float]]:
    """(action, P0, v_y) of each decision; the action's outcome is the next touch-down's state."""
    return list(zip(log.action, log.lateral_offset_m, log.lateral_velocity_m_s, strict=True))


def train_balance(robot: RobotSpec, pattern: TfsPattern, basic: Any, agent: BalanceAgent, v0: float,
                  trials: int, lateral: LateralStart | None = None, target_steps: int = TARGET_STEPS,
                  progress: Callable[[BalanceTrialRecord], None] = lambda r: None,
                  heading_gain: float = 0.0) -> BalanceTrainingRun:
    """The loop of the module docstring; ``progress(record)`` after every trial."""
    run = BalanceTrainingRun()
    start = time.perf_counter()
    for k in range(1, trials + 1):
        t0 = time.perf_counter()
        trial = run_balance_trial(robot, pattern, basic, agent, v0, lateral, max_steps=target_steps,
                                  heading_gain=heading_gain)
        rec = BalanceTrialRecord(k, trial.steps, round(trial.time_walked_s, 3), trial.fell, trial.fall_reason,
                                 round(time.perf_counter() - t0, 2))
        run.trials.append(rec)
        if trial.steps >= target_steps and not trial.fell:
            run.trials_to_target = k
            run.decisions = _decisions(trial.log)
        progress(rec)
        if run.trials_to_target is not None:
            break
    run.wall_time_s = time.perf_counter() - start
    return run

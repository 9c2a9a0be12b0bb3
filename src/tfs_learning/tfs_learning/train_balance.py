"""Training of a frontal balance agent (thesis 6.3.1 fig. 6.7, 7.2 fig. 7.2).

A trial walks the 3D robot from the touch-down start with the basic pattern, the agent choosing
the frontal parameter at every touch-down and learning online, until it falls or reaches
``target_steps``. Learning is accumulative: one agent over all trials. Training stops at the
first trial that reaches the target (the thesis's "the experiment was terminated when the target
of 50 steps of stable walking was achieved") or after ``trials``.

With ``check_s`` (beyond the thesis: a trained policy, learning off, should walk on), every trial
walks up to ``check_s`` seconds instead, and one that walks it through is followed by a check: a
copy of the agent with learning off walks ``check_s`` seconds from the same start. Training then
stops at the first check that passes (no fall; with ``max_spread``, also its lateral motion
periodic: ``touchdown_lateral_speed_spread`` within it), not at the first trial that reaches the
target; a check that fails leaves the agent as it was, and training goes on. ``trials_to_target`` is still the
first trial that walked ``target_steps`` steps (its first steps are those of the shorter trial,
learning included), the thesis's count.

Deterministic for a seed: the trials start from the same state, the episodes have no
randomness, and the only random choice, the tie-break between equally valued actions, comes
from the learner's generator seeded with ``seed``.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N
from tfs_controller.gait_summary import GaitLog, summarize_arrays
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
class FrozenCheck(BalanceTrialRecord):
    """A check of the agent with learning off after ``trial`` (module docstring)."""

    lateral_spread: float | None = None  # the walk's touchdown_lateral_speed_spread (tfs walk's)
    passed: bool = False  # no fall, and the spread within max_spread when one is asked


@dataclass
class BalanceTrainingRun:
    trials: list[BalanceTrialRecord] = field(default_factory=list)
    trials_to_target: int | None = None
    checks: list[FrozenCheck] = field(default_factory=list)
    check_s: float | None = None
    max_spread: float | None = None
    wall_time_s: float = 0.0
    decisions: list[tuple[float, float, float]] = field(default_factory=list)  # (action, P0 m, v_y m/s)

    @property
    def best_steps(self) -> int:
        return max((t.steps for t in self.trials), default=0)

    @property
    def checked(self) -> FrozenCheck | None:
        """The check training stopped at (None: none passed, or no checks)."""
        return next((c for c in self.checks if c.passed), None)

    @property
    def done(self) -> bool:
        """Training reached what it was asked: the target, and with ``check_s`` a check walked through."""
        return self.trials_to_target is not None and (self.check_s is None or self.checked is not None)

    def to_dict(self) -> dict[str, Any]:
        out = {"trials": len(self.trials), "trials_to_target": self.trials_to_target,
               "best_steps": self.best_steps, "wall_time_s": round(self.wall_time_s, 1),
               "history": [vars(t) for t in self.trials]}
        if self.check_s is not None:
            out |= self.check_summary() | {"checks": [vars(c) for c in self.checks]}
        return out

    def check_summary(self) -> dict[str, Any]:
        """The learning-off check training stopped at (``check_s``; empty without checks)."""
        if self.check_s is None:
            return {}
        checked = self.checked
        return {"check_s": self.check_s, "check_max_spread": self.max_spread,
                "trials_to_check": None if checked is None else checked.trial,
                "check_lateral_spread": None if checked is None else checked.lateral_spread}


def _decisions(log: BalanceLog) -> list[tuple[float, float, float]]:
    """(action, P0, v_y) of each decision; the action's outcome is the next touch-down's state."""
    return list(zip(log.action, log.lateral_offset_m, log.lateral_velocity_m_s, strict=True))


def check_too_short(pattern: TfsPattern, target_steps: int, check_s: float | None) -> str | None:
    """Why a check of ``check_s`` cannot follow a trial of the target (None: it can): shorter than
    the ``target_steps`` steps take (a step lasts Ts = pi / omega_h)."""
    needed = target_steps * math.pi / pattern.omega_h_rad_s
    if check_s is None or check_s >= needed:
        return None
    return f"{check_s:g} s is shorter than the {target_steps} steps of the target take ({needed:.1f} s)"


def _frozen_check(robot: RobotSpec, pattern: TfsPattern, basic: Any, agent: BalanceAgent, v0: float,
                  lateral: LateralStart | None, check_s: float, heading_gain: float, trial: int,
                  max_spread: float | None) -> FrozenCheck:
    """The agent as it is now, learning off (as ``tfs walk --agent balance`` loads it), for ``check_s``;
    its lateral spread from the same per-tick log and summary as ``tfs walk``'s (ground truth, a
    measure of the walk: the agent never sees it)."""
    frozen = copy.deepcopy(agent)
    frozen.learning = False
    t0 = time.perf_counter()
    log = GaitLog(CONTACT_THRESHOLD_N)
    walk = run_balance_trial(robot, pattern, basic, frozen, v0, lateral, max_steps=None, max_duration_s=check_s,
                             heading_gain=heading_gain, gait_log=log)
    spread = summarize_arrays(log.arrays(), mass_kg=robot.total_mass_kg(),
                              duration_s=check_s).get("touchdown_lateral_speed_spread")
    passed = not walk.fell and (max_spread is None or (spread is not None and spread <= max_spread))
    return FrozenCheck(trial, walk.steps, round(walk.time_walked_s, 3), walk.fell, walk.fall_reason,
                       round(time.perf_counter() - t0, 2), None if spread is None else round(spread, 4), passed)


def train_balance(robot: RobotSpec, pattern: TfsPattern, basic: Any, agent: BalanceAgent, v0: float,
                  trials: int, lateral: LateralStart | None = None, target_steps: int = TARGET_STEPS,
                  progress: Callable[[BalanceTrialRecord], None] = lambda r: None,
                  heading_gain: float = 0.0, check_s: float | None = None,
                  on_check: Callable[[FrozenCheck], None] = lambda c: None,
                  max_spread: float | None = None) -> BalanceTrainingRun:
    """The loop of the module docstring; ``progress(record)`` after every trial, ``on_check`` after
    every check."""
    too_short = check_too_short(pattern, target_steps, check_s)
    if too_short:
        raise ValueError(f"check: {too_short}")
    run = BalanceTrainingRun(check_s=check_s, max_spread=max_spread)
    start = time.perf_counter()
    for k in range(1, trials + 1):
        t0 = time.perf_counter()
        trial = run_balance_trial(robot, pattern, basic, agent, v0, lateral,
                                  max_steps=target_steps if check_s is None else None, max_duration_s=check_s,
                                  heading_gain=heading_gain)
        rec = BalanceTrialRecord(k, trial.steps, round(trial.time_walked_s, 3), trial.fell, trial.fall_reason,
                                 round(time.perf_counter() - t0, 2))
        run.trials.append(rec)
        if run.trials_to_target is None and trial.steps >= target_steps and (check_s is not None or not trial.fell):
            run.trials_to_target = k
            run.decisions = _decisions(trial.log)[:target_steps]
        progress(rec)
        if check_s is not None and not trial.fell:
            run.checks.append(_frozen_check(robot, pattern, basic, agent, v0, lateral, check_s, heading_gain, k,
                                            max_spread))
            on_check(run.checks[-1])
        if run.done:
            break
    run.wall_time_s = time.perf_counter() - start
    return run

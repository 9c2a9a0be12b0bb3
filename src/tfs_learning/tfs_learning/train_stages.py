"""Training the balance agents of a variable-speed scenario in the scenario itself (thesis 6.4, 7.3).

One CMAC per basic pattern (the thesis: "each walking pattern is just assigned a CMAC network"),
all learning in the same walk: a trial walks the scenario from its touch-down start, each basic
pattern from its step with its own agent, until a fall or the scenario's duration. The decision
at a stage's first touch-down already belongs to the new pattern's agent, rewarded against that
pattern's motion ("walking in transition and afterwards are both based on the dynamics formulation
of the final motion", 6.4). Learning is accumulative over trials; training stops at the first
trial that walks the whole duration, or after ``trials``.

Each agent's target (its basic pattern's touch-down state, ``BalanceAgent.target``) is the mean
over that pattern's touch-downs in the scenario walked unadjusted, its first two after the switch
left out (the transition); a stage the unadjusted walk does not reach, or reaches for fewer than
three touch-downs, takes its pattern's own walk from the touch-down start (``measure_target``).
Deterministic for a seed, as ``train_balance``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from mujoco_bridge.core.robot import RobotSpec
from tfs_controller.initial_state_3d import LateralStart
from tfs_learning.balance_runner import BalanceLog, BalanceTrial, Stage, measure_target, run_balance_trial
from tfs_learning.train_balance import BalanceTrainingRun, BalanceTrialRecord

TRANSITION_STEPS = 2  # touch-downs after a switch left out of the new pattern's target


def _walk(robot: RobotSpec, first: Stage, stages: list[Stage], v0: float, lateral: LateralStart | None,
          duration_s: float, heading_gain: float, strategy: str) -> BalanceTrial:
    """One walk of the scenario, each stage's agent as it is (learning or not)."""
    return run_balance_trial(robot, first.pattern, first.basic, first.agent, v0, lateral, max_steps=None,
                             max_duration_s=duration_s, strategy=strategy, heading_gain=heading_gain, stages=stages,
                             name=first.name)


def stage_targets(robot: RobotSpec, first: Stage, stages: list[Stage], v0: float, lateral: LateralStart | None,
                  duration_s: float, heading_gain: float, strategy: str) -> dict[str, tuple[float, float]]:
    """Each basic pattern's touch-down state in the scenario walked unadjusted (module docstring)."""
    bare = [replace(st, agent=None) for st in (first, *stages)]
    walk = _walk(robot, bare[0], bare[1:], v0, lateral, duration_s, heading_gain, strategy)
    log: BalanceLog = walk.log
    fell_last = 1 if walk.fell else 0  # the fall has begun at the last touch-down
    out: dict[str, tuple[float, float]] = {}
    for i, st in enumerate(bare):
        idx = [k for k, name in enumerate(log.stage[:len(log.stage) - fell_last]) if name == st.name]
        skip = 0 if i == 0 else TRANSITION_STEPS
        idx = idx[skip:]
        if len(idx) >= 3:
            out[st.name] = (float(np.mean([log.theta_rad[k] for k in idx])),
                            float(np.mean([log.theta_dot_rad_s[k] for k in idx])))
        else:
            out[st.name] = measure_target(robot, st.pattern, st.basic, v0, lateral, strategy=strategy,
                                          heading_gain=heading_gain)
    return out


def train_stages(robot: RobotSpec, first: Stage, stages: list[Stage], v0: float, lateral: LateralStart | None,
                 duration_s: float, trials: int, heading_gain: float, strategy: str,
                 progress: Callable[[BalanceTrialRecord], None] = lambda r: None) -> BalanceTrainingRun:
    """The loop of the module docstring (every stage's agent learning); ``progress`` after each trial."""
    run = BalanceTrainingRun()
    start = time.perf_counter()
    for k in range(1, trials + 1):
        t0 = time.perf_counter()
        walk = _walk(robot, first, stages, v0, lateral, duration_s, heading_gain, strategy)
        rec = BalanceTrialRecord(k, walk.steps, round(walk.time_walked_s, 3), walk.fell, walk.fall_reason,
                                 round(time.perf_counter() - t0, 2))
        run.trials.append(rec)
        if not walk.fell:  # a walk ends at its duration or a fall
            run.trials_to_target = k
        progress(rec)
        if run.trials_to_target is not None:
            break
    run.wall_time_s = time.perf_counter() - start
    return run

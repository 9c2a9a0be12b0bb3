"""Training of the stride-frequency agent on the six learning tasks of thesis 5.1.2.

Task k pushes the walking robot with a force drawn from its class (5.1.1: f_s [10, 30) N,
f_m [30, 50), f_l [50, 70); tasks 1-3 forward, 4-6 backward) for T_k seconds (4.0, 3.0, 1.2,
1.5, 1.0, 0.7 s: longer than the robot takes without adjustment). A trial walks from v0 for
``SETTLE_S``, plus a random fraction of a step (so pushes start at every phase), is pushed,
and walks ``AFTER_S`` more; its objective is met when the robot does not fall. A task is met
when its objective is met in ``MET_IN_A_ROW`` trials in a row. Trials go round the tasks not yet
met (one agent learns them all) until every task is met or ``trials`` run out.

Our readings: every task starts at the basic pattern's omega_h (the thesis starts tasks 1-3 at
a "small" and 4-6 at a "big" frequency class, 3.5 and 6.3 rad/s, outside the range this
robot walks at: table 5.1's 3-5.1 rad/s), and the objective asks for survival, the agent
being free to choose the frequency.

Deterministic for a seed: the forces and phases come from ``numpy.random.default_rng(seed)``
and each trial is an in-process episode with no randomness.

Batches (``batch``): trials run through the one episode runner (mujoco_bridge.runner, local
processes or Ray), ``batch`` at a time, each on a copy of the agent as it stood when the batch
began; each copy's Q updates are replayed into the agent in trial order (Q-learning is
off-policy: transitions gathered by a slightly older policy are still valid ones). ``batch`` 1,
the default, is the thesis's one-trial-at-a-time learning, exactly: the copy learns what the
agent would have, and the replay gives the agent the same weights.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mujoco_bridge.core.pushes import Push
from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.runner import WORKERS, Runner
from tfs_controller.core.push_posture import PushPosture
from tfs_controller.core.push_stiffness import PushStiffness, PushStiffnessConfig
from tfs_learning.core.stride_agent import StrideAgent
from tfs_learning.stride_runner import run_with_agent
from tfs_pattern_gen.core.tfs import TfsPattern

FORCE_RANGES_N = ((10.0, 30.0), (30.0, 50.0), (50.0, 70.0))
TASK_DURATIONS_S = (4.0, 3.0, 1.2, 1.5, 1.0, 0.7)
SETTLE_S = 2.0
AFTER_S = 3.0
MET_IN_A_ROW = 3
V0_MPS = 0.8


@dataclass(frozen=True)
class Task:
    number: int  # 1..6
    sign: float  # +1 forward, -1 backward
    force_range_n: tuple[float, float]
    duration_s: float


TASKS = tuple(Task(k + 1, 1.0 if k < 3 else -1.0, FORCE_RANGES_N[k % 3], TASK_DURATIONS_S[k]) for k in range(6))


@dataclass
class TrialRecord:
    trial: int
    task: int
    force_n: float
    start_s: float
    success: bool
    fall_time_s: float | None
    steps: int
    wall_s: float


@dataclass
class TrainingRun:
    trials: list[TrialRecord] = field(default_factory=list)
    tasks_met: list[int] = field(default_factory=list)
    wall_time_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"trials": len(self.trials), "tasks_met": self.tasks_met, "wall_time_s": round(self.wall_time_s, 1),
                "history": [vars(t) for t in self.trials]}


def trial_pushes(task: Task, rng: np.random.Generator, step_period_s: float) -> tuple[list[Push], float]:
    force = task.sign * float(rng.uniform(*task.force_range_n))
    start = SETTLE_S + float(rng.uniform(0.0, step_period_s))
    return [Push(start, start + task.duration_s, force)], start


def _trial_job(job: dict[str, Any]) -> dict[str, Any]:
    """One trial on the job's copy of the agent; its result and the copy's Q-update journal."""
    agent: StrideAgent = job["agent"]
    agent.learner.journal = []
    t_wall = time.perf_counter()
    stiffness = PushStiffness(job["stiffness"]) if job.get("stiffness") is not None else None
    res, _ = run_with_agent(job["robot"], job["pattern"], agent, V0_MPS, job["duration_s"], job["pushes"],
                            posture=job.get("posture"), stiffness=stiffness)
    return {"fell": res.fell, "fall_time_s": res.fall_time_s, "touchdowns": res.touchdowns,
            "wall_s": time.perf_counter() - t_wall, "journal": agent.learner.journal}


def train(robot: RobotSpec, pattern: TfsPattern, agent: StrideAgent, trials: int, seed: int,
          tasks: tuple[Task, ...] = TASKS, progress: Callable[[TrialRecord, int], None] = lambda r, n: None,
          batch: int = 1, backend: str = "local", workers: int = WORKERS, address: str | None = None,
          stiffness: PushStiffnessConfig | None = None, posture: PushPosture | None = None) -> TrainingRun:
    """The loop of the module docstring; ``progress(record, tasks_met)`` after every trial.
    ``stiffness``: every trial walks with the push stiffness reflex of these settings; ``posture``:
    and with (a fresh copy of) this push posture."""
    rng = np.random.default_rng(seed)
    run = TrainingRun()
    streak = {t.number: 0 for t in tasks}
    start = time.perf_counter()
    pending = list(tasks)
    k = 0
    with Runner(backend, workers if batch > 1 else 1, address) as runner:
        while pending and len(run.trials) < trials:
            n = min(batch, trials - len(run.trials))
            chosen = [pending[(k + j) % len(pending)] for j in range(n)]
            jobs: list[dict[str, Any]] = []
            for task in chosen:
                pushes, t0 = trial_pushes(task, rng, pattern.step_period_s)
                jobs.append({"robot": robot, "pattern": pattern, "agent": copy.deepcopy(agent), "pushes": pushes,
                             "duration_s": t0 + task.duration_s + AFTER_S, "t0": t0, "stiffness": stiffness,
                             "posture": copy.deepcopy(posture)})
            for task, job, out in zip(chosen, jobs, runner.map(_trial_job, jobs), strict=True):
                agent.learner.replay(out["journal"])
                rec = TrialRecord(len(run.trials) + 1, task.number, job["pushes"][0].force_n, job["t0"],
                                  not out["fell"], out["fall_time_s"], out["touchdowns"], out["wall_s"])
                run.trials.append(rec)
                if task in pending:  # a batch may hold trials of a task met earlier in it
                    streak[task.number] = streak[task.number] + 1 if rec.success else 0
                    if streak[task.number] >= MET_IN_A_ROW:
                        run.tasks_met.append(task.number)
                        pending.remove(task)
                    else:
                        k += 1
                progress(rec, len(run.tasks_met))
    run.tasks_met.sort()
    run.wall_time_s = time.perf_counter() - start
    return run

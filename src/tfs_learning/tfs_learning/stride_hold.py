"""The held-omega search: can any one stride frequency carry the robot through a learning task?

The stride agent (thesis 5.1) has one lever, omega_h. Before asking a learner to find a sequence
of omega_h values, this asks the plainest question: for each learning task of 5.1.2, each of
``draws`` pushes drawn as training draws them (``train_stride.trial_pushes``), and each omega_h of
a grid, does the robot walk the trial through when omega_h is switched to that value once the
push is sensed and held there to the trial's end? A task where no held value walks most draws
leaves a learner little to find with the same lever.

- ``hold_from``: ``touchdown``, at the first touch-down whose state has a force class (as the
  agent decides, 5.1.1); ``push``, the tick the observer's estimate, smoothed as the push
  stiffness reflex smooths it (it jumps at touch-downs), reaches the lowest force class (10 N),
  mid-step (the phase carries on; only its rate changes).
- ``start``: ``nominal``, trials start at the basic pattern's omega_h (our reading of the tasks);
  ``thesis``, 5.1.2's starting classes: forward tasks at omega_s (3.5 rad/s), backward tasks at
  omega_b (6.3 rad/s).

The hold is armed from ``SETTLE_S``, the earliest a training push starts: the observer misreads
the first steps of a walk started away from its pattern's pace (at 6.3 rad/s from 0.8 m/s it
reads 40 N unpushed within the first second), and the question here is the lever, not the
sensing. The push is sensed by the push-force observer (``StrideAgentHook``), never read from ground
truth; ground truth only places the pushes, as in training. Held at the start's own omega_h the
trial is the unadjusted walk, tick for tick.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.core.sim import BipedSim, SensorReading
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.runner import WORKERS, Runner
from tfs_controller.core.low_pass import LowPass
from tfs_controller.core.push_posture import PushPosture
from tfs_controller.core.push_stiffness import PushStiffness, PushStiffnessConfig
from tfs_controller.core.supervisor import apply_params
from tfs_controller.core.walking import WalkingController
from tfs_controller.episode import run_episode
from tfs_learning.stride_runner import FORCE_CLASSES_N, StrideAgentHook, agent_state
from tfs_learning.train_stride import AFTER_S, SETTLE_S, V0_MPS, Task, trial_pushes
from tfs_pattern_gen.core.tfs import TfsPattern

HOLD_FROM = ("touchdown", "push")
STARTS = ("nominal", "thesis")
THESIS_START_RAD_S = {1.0: 3.5, -1.0: 6.3}  # 5.1.2: omega_s's and omega_b's omega_t, by push sign


class HeldOmegaHook:
    """Per-tick hook: sensing (and the aids) as the agent walks, omega_h switched once, then held."""

    def __init__(self, robot: RobotSpec, omega_rad_s: float, hold_from: str, posture: PushPosture | None,
                 stiffness: PushStiffness | None, armed_from_s: float = 0.0) -> None:
        self.omega = omega_rad_s
        self.armed_from_s = armed_from_s
        self.hold_from = hold_from
        self.sensing = StrideAgentHook(None, robot, posture=posture, stiffness=stiffness)
        self._touchdowns = 0
        self._force_filter = LowPass(PushStiffnessConfig().filter_s)
        self.held_at_s: float | None = None

    def __call__(self, sim: BipedSim, s: SensorReading, ctrl: WalkingController) -> None:
        self.sensing(sim, s, ctrl)
        if self.held_at_s is not None:
            return
        if self.hold_from == "push":
            filtered_n = self._force_filter.update(self.sensing.push_force_n, self.sensing.dt)
            if sim.episode_time_s < self.armed_from_s:
                return
            sensed = abs(filtered_n) >= FORCE_CLASSES_N[0][0]
        else:
            if sim.episode_time_s < self.armed_from_s or ctrl.support.touchdowns == self._touchdowns:
                return
            self._touchdowns = ctrl.support.touchdowns
            sensed = agent_state(self.sensing.last_state)[2] != 0.0 if self.sensing.last_state else False
        if sensed:
            self.held_at_s = sim.episode_time_s
            if abs(self.omega - ctrl.pattern.omega_h_rad_s) > 1e-12:
                ctrl.set_pattern(apply_params(ctrl.pattern, {"omega_h_rad_s": self.omega}))


@dataclass
class HoldOutcome:
    task: int
    draw: int
    force_n: float
    push_start_s: float
    omega_rad_s: float
    walked: bool
    fall_time_s: float | None
    held_at_s: float | None


@dataclass
class HoldSearch:
    tasks: list[int]
    omegas_rad_s: list[float]
    draws: int
    outcomes: list[HoldOutcome] = field(default_factory=list)

    def walked(self, task: int, omega_rad_s: float) -> int:
        return sum(o.walked for o in self.outcomes if o.task == task and o.omega_rad_s == omega_rad_s)

    def to_dict(self) -> dict[str, Any]:
        return {"tasks": self.tasks, "omegas_rad_s": self.omegas_rad_s, "draws": self.draws,
                "walked": {str(t): {f"{w:g}": self.walked(t, w) for w in self.omegas_rad_s} for t in self.tasks},
                "outcomes": [vars(o) for o in self.outcomes]}


def start_pattern(pattern: TfsPattern, task: Task, start: str) -> TfsPattern:
    if start == "nominal":
        return pattern
    return apply_params(pattern, {"omega_h_rad_s": THESIS_START_RAD_S[task.sign]})


def _hold_job(job: dict[str, Any]) -> dict[str, Any]:
    stiffness = PushStiffness(job["stiffness"]) if job["stiffness"] is not None else None
    hook = HeldOmegaHook(job["robot"], job["omega"], job["hold_from"], job["posture"], stiffness, SETTLE_S)
    res = run_episode(job["robot"], parse_terrain("flat"), job["pattern"], V0_MPS, job["duration_s"], job["pushes"],
                      tick_hook=hook)
    return {"fell": res.fell, "fall_time_s": res.fall_time_s, "held_at_s": hook.held_at_s}


def hold_search(robot: RobotSpec, pattern: TfsPattern, tasks: tuple[Task, ...], omegas_rad_s: tuple[float, ...],
                draws: int, seed: int, hold_from: str = "touchdown", start: str = "nominal",
                stiffness: PushStiffnessConfig | None = None, posture: PushPosture | None = None,
                progress: Callable[[HoldOutcome], None] = lambda o: None, backend: str = "local",
                workers: int = WORKERS, address: str | None = None) -> HoldSearch:
    """Every (task, draw, omega) trial of the module docstring; the same pushes for every omega.
    Deterministic for ``seed``: pushes from ``numpy.random.default_rng(seed)``, task by task."""
    if hold_from not in HOLD_FROM:
        raise ValueError(f"hold_from {hold_from!r}: must be one of {', '.join(HOLD_FROM)}")
    if start not in STARTS:
        raise ValueError(f"start {start!r}: must be one of {', '.join(STARTS)}")
    rng = np.random.default_rng(seed)
    jobs: list[dict[str, Any]] = []
    keys: list[tuple[int, int, float, float, float]] = []
    for task in tasks:
        number = task.number
        first = start_pattern(pattern, task, start)
        for draw in range(draws):
            pushes, t0 = trial_pushes(task, rng, first.step_period_s)
            for omega in omegas_rad_s:
                jobs.append({"robot": robot, "pattern": first, "pushes": pushes, "omega": omega,
                             "duration_s": t0 + task.duration_s + AFTER_S, "hold_from": hold_from,
                             "stiffness": stiffness, "posture": copy.deepcopy(posture)})
                keys.append((number, draw, pushes[0].force_n, t0, omega))
    search = HoldSearch([t.number for t in tasks], list(omegas_rad_s), draws)

    def collect(i: int, out: dict[str, Any]) -> None:
        number, draw, force, t0, omega = keys[i]
        outcome = HoldOutcome(number, draw, force, t0, omega, not out["fell"], out["fall_time_s"], out["held_at_s"])
        search.outcomes.append(outcome)
        progress(outcome)

    with Runner(backend, workers, address) as runner:
        runner.map(_hold_job, jobs, on_result=collect)
    order = {k: i for i, k in enumerate((k[0], k[1], k[4]) for k in keys)}
    search.outcomes.sort(key=lambda o: order[(o.task, o.draw, o.omega_rad_s)])
    return search

"""The search for a basic frontal pattern (thesis 6.3.1): eq 6.11's (c1, R1, c2) whose first step
ends in the lateral state it started from.

The thesis tuned (c1, R1, c2) "by trial and error" until "similar initial and end dynamic
conditions including both position and velocity of the robot"; here CMA-ES does it. The lateral
state of a step is taken in its stance leg's sense: the whole-body CoM's lateral offset from the
stance ankle (positive toward the midline) and its lateral velocity toward the stance foot. At the
start it is the touch-down start's (initial_state_3d); at the end of the first step, at the next
touch-down, it is measured the same way against the new stance foot, so a periodic gait repeats it.
The measure is ground truth: this is an offline design tool, like the GA's fitness, and its
result is a pattern file that the controller then plays with sensed inputs only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cma
import numpy as np

from mujoco_bridge.core.robot import FEET, RobotSpec
from mujoco_bridge.core.terrain import Terrain
from tfs_controller.core.gains import WalkingGains
from tfs_controller.episode import Episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_pattern_gen.core.frontal import FrontalPattern
from tfs_pattern_gen.core.tfs import TfsPattern

MAX_STEP_FACTOR = 2.0  # a first step longer than this many step periods has stalled: a failure
FAILED_COST = 1e3


@dataclass(frozen=True)
class LateralState:
    """CoM lateral offset from the stance ankle toward the midline (m) and its velocity toward the
    stance foot (m/s)."""

    offset_m: float
    velocity_m_s: float


@dataclass
class StepOutcome:
    start: LateralState
    end: LateralState | None  # None: fell or never touched down
    steps_walked: int = 0  # touch-downs before a fall within ``steps`` (the check's horizon)

    def relative_errors(self) -> tuple[float, float]:
        """|end - start| / |start| of the offset and the velocity (inf when the step failed)."""
        if self.end is None:
            return math.inf, math.inf
        return (abs(self.end.offset_m - self.start.offset_m) / max(abs(self.start.offset_m), 1e-9),
                abs(self.end.velocity_m_s - self.start.velocity_m_s) / max(abs(self.start.velocity_m_s), 1e-9))


def lateral_state(episode: Episode) -> LateralState:
    """The lateral state of ``episode`` now, against its current stance foot (module docstring)."""
    sim, stance = episode.sim, episode.ctrl.stance
    ankle = sim.data.xanchor[sim.model.joint(f"{FEET[stance]}_ankle").id]
    truth = sim.ground_truth()
    side = 1.0 if stance == 0 else -1.0  # the left foot is on the +y side of the midline
    return LateralState(side * (float(ankle[1]) - float(truth.com_position_m[1])),
                        side * float(truth.trunk_linear_velocity_m_s[1]))


def first_step(robot: RobotSpec, terrain: Terrain, pattern: TfsPattern, frontal: FrontalPattern, v0: float,
               lateral: LateralStart, gains: WalkingGains | None = None, steps: int = 1) -> StepOutcome:
    """Walk from the touch-down start until the first touch-down (and on to ``steps`` of them)."""
    period = math.pi / pattern.omega_h_rad_s
    duration = MAX_STEP_FACTOR * period * steps
    ep = Episode(robot, terrain, pattern, v0, duration, gains=gains, frontal=frontal, lateral=lateral)
    start = lateral_state(ep)
    end = None
    try:
        while ep.tick():
            n = ep.ctrl.support.touchdowns
            if n == 1 and end is None:
                end = lateral_state(ep)
            if n >= steps:
                break
        walked = ep.ctrl.support.touchdowns
        if ep.result.fell and walked < 1:
            end = None
    finally:
        ep.close()
    return StepOutcome(start, end, walked)


@dataclass
class SearchResult:
    halves: tuple[float, float, float]  # (c1, R1, c2)
    outcome: StepOutcome
    evaluations: int
    history: list[float] = field(default_factory=list)  # best cost per generation


def search_basic_frontal(robot: RobotSpec, terrain: Terrain, pattern: TfsPattern, frontal: FrontalPattern,
                         v0: float, lateral: LateralStart, gains: WalkingGains | None = None, seed: int = 1,
                         generations: int = 20, popsize: int = 8,
                         start: tuple[float, float, float] | None = None) -> SearchResult:
    """CMA-ES over (c1, R1, c2) of eq 6.11 (D1 from ``frontal``): least end-versus-start mismatch."""
    x0 = np.array(start if start is not None else (0.0, 1.0, 0.0), dtype=float)

    def cost(x: np.ndarray) -> float:
        try:
            candidate = frontal.with_halves(float(x[0]), float(x[1]), float(x[2]))
        except ValueError:
            return FAILED_COST
        e_pos, e_vel = first_step(robot, terrain, pattern, candidate, v0, lateral, gains).relative_errors()
        # the worse of the two errors leads (the acceptance bound is on each), the other breaks ties
        if not math.isfinite(e_pos + e_vel):
            return FAILED_COST
        return max(e_pos, e_vel) ** 2 + 0.1 * (e_pos ** 2 + e_vel ** 2)

    options = {"seed": seed, "popsize": popsize, "maxiter": generations, "verbose": -9,
               "bounds": [[-0.5, 0.0, -0.5], [0.5, 3.0, 0.5]]}
    es = cma.CMAEvolutionStrategy(x0, 0.1 if start is None else 0.03, options)
    history: list[float] = []
    evaluations = 0
    while not es.stop():
        xs = es.ask()
        costs = [cost(np.asarray(x)) for x in xs]
        evaluations += len(xs)
        es.tell(xs, costs)
        history.append(float(min(costs)))
    best = tuple(float(v) for v in es.result.xbest)
    c1, r1, c2 = best
    outcome = first_step(robot, terrain, pattern, frontal.with_halves(c1, r1, c2), v0, lateral, gains)
    return SearchResult((c1, r1, c2), outcome, evaluations, history)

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

Strategy 2 (thesis 7.1-7.2, ``search_damping``): the basic pattern is ``(R_y, phi)`` "which can
result in the end dynamics (position and velocity) similar to the initial dynamics, together with
an assigned initial lateral velocity v_y0 and a damping factor k_d". CMA-ES searches R_y, k_d and
the start's roll rate (v_y0) at a given phi (0: the thesis's basic pattern), same cost.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import cma
import numpy as np

from mujoco_bridge.core.robot import FEET, RobotSpec
from mujoco_bridge.core.terrain import Terrain
from tfs_controller.core.gains import WalkingGains
from tfs_controller.episode import Episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_pattern_gen.core.frontal import MAX_K_D_NM_S_M, DampingPattern, FrontalPattern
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
    ends: list[LateralState] = field(default_factory=list)  # at each touch-down within ``steps``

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
    ends: list[LateralState] = []
    try:
        while ep.tick():
            n = ep.ctrl.support.touchdowns
            if n > len(ends):
                ends.append(lateral_state(ep))
            if n == 1 and end is None:
                end = ends[0]
            if n >= steps:
                break
        walked = ep.ctrl.support.touchdowns
        if ep.result.fell and walked < 1:
            end = None
    finally:
        ep.close()
    return StepOutcome(start, end, walked, ends)


def _minimise(es: Any, cost: Callable[[np.ndarray], float]) -> tuple[int, list[float]]:
    """Run a CMA-ES to its stop: (evaluations, best cost per generation)."""
    history: list[float] = []
    evaluations = 0
    while not es.stop():
        xs = es.ask()
        costs = [cost(np.asarray(x)) for x in xs]
        evaluations += len(xs)
        es.tell(xs, costs)
        history.append(float(min(costs)))
    return evaluations, history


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
    evaluations, history = _minimise(es, cost)
    best = tuple(float(v) for v in es.result.xbest)
    c1, r1, c2 = best
    outcome = first_step(robot, terrain, pattern, frontal.with_halves(c1, r1, c2), v0, lateral, gains)
    return SearchResult((c1, r1, c2), outcome, evaluations, history)


@dataclass
class DampingSearchResult:
    damping: DampingPattern
    lateral: LateralStart  # the start it was found with (v_y0 as a hip roll rate)
    outcome: StepOutcome
    evaluations: int
    history: list[float] = field(default_factory=list)  # best cost per generation


# Bounds of (R_y m, ln k_d, start roll rate rad/s): R_y up to 0.15 m (the CoM's excursion is about
# half the hip spacing: 0.039 m on hoap1, 0.08 m on nusbip3d), k_d 0.05-2000 N m s/m.
DAMPING_BOUNDS = ([0.0, math.log(0.05), 0.2], [0.15, math.log(2e3), 3.0])


MISSED_STEP_COST = 10.0  # a step short of ``match_steps`` (a fall): more than any mismatch of a walked one


def _mismatch(outcome: StepOutcome, match_steps: int = 1) -> float:
    """search_basic_frontal's cost of the first step; with ``match_steps`` > 1 the mean of that
    cost over the first ``match_steps`` touch-downs, each against the start, a step not reached
    (a fall) counting MISSED_STEP_COST, so that walking further is already better."""
    if not outcome.ends:
        return FAILED_COST
    total = MISSED_STEP_COST * max(match_steps - len(outcome.ends), 0)
    for end in outcome.ends[:match_steps]:
        e_pos, e_vel = StepOutcome(outcome.start, end).relative_errors()
        total += min(max(e_pos, e_vel) ** 2 + 0.1 * (e_pos ** 2 + e_vel ** 2), MISSED_STEP_COST)
    return total / match_steps


def search_damping(robot: RobotSpec, terrain: Terrain, pattern: TfsPattern, frontal: FrontalPattern,
                   v0: float, start_hip_roll_rad: float = 0.0, phi_m_s: float = 0.0,
                   gains: WalkingGains | None = None, seed: int = 1, generations: int = 20, popsize: int = 8,
                   start: tuple[float, float, float] | None = None, match_steps: int = 1) -> DampingSearchResult:
    """CMA-ES over (R_y, k_d, start roll rate) of strategy 2 at ``phi_m_s``: least end-versus-start
    mismatch of the first step (``search_basic_frontal``'s cost; ``match_steps`` > 1: of each of
    the first ``match_steps`` steps). ``start``: (R_y m, k_d N m s/m, roll rate rad/s) to start
    from, with a smaller step."""
    period = math.pi / pattern.omega_h_rad_s
    if start is None:
        from tfs_controller.initial_state_3d import natural_roll_rate_rad_s

        rate0 = natural_roll_rate_rad_s(robot, period)
        # eq 7.2 at t = 0 equal to the start's lateral speed (hip roll rate x hip height)
        r_y0 = rate0 * (robot.thigh.length_m + robot.shank.length_m) / pattern.omega_h_rad_s
        x0 = np.array([r_y0, math.log(5.0), rate0])
    else:
        x0 = np.array([start[0], math.log(start[1]), start[2]])

    def unpack(x: np.ndarray) -> tuple[DampingPattern, LateralStart]:
        k_d = min(math.exp(float(x[1])), MAX_K_D_NM_S_M)
        return (DampingPattern(max(float(x[0]), 0.0), phi_m_s, k_d),
                LateralStart(start_hip_roll_rad, float(x[2])))

    def cost(x: np.ndarray) -> float:
        try:
            damping, lateral = unpack(x)
        except ValueError:
            return FAILED_COST
        outcome = first_step(robot, terrain, pattern, frontal.with_damping(damping), v0, lateral, gains,
                             steps=match_steps)
        return _mismatch(outcome, match_steps)

    sigma = 1.0 if start is None else 0.3
    options = {"seed": seed, "popsize": popsize, "maxiter": generations, "verbose": -9,
               "bounds": [list(b) for b in DAMPING_BOUNDS], "CMA_stds": [0.01, 1.0, 0.3]}
    es = cma.CMAEvolutionStrategy(x0, sigma, options)
    evaluations, history = _minimise(es, cost)
    damping, lateral = unpack(np.asarray(es.result.xbest))
    outcome = first_step(robot, terrain, pattern, frontal.with_damping(damping), v0, lateral, gains)
    return DampingSearchResult(damping, lateral, outcome, evaluations, history)

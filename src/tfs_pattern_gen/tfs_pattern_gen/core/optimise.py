"""One GAOFSF run (thesis 3.2-3.3): a robot, a terrain slope, targets -> the best chromosome and its record.

Shared by ``tfs optimize`` (one run, written to a pattern file) and ``tfs fit``
(several seeds screened by walking). Plain Python and numpy: no MuJoCo, no ROS.
A 3D objective (core.fitness_3d.OBJECTIVES_3D; a 3D robot's op2) optimises the 24 genes of
eq 6.9 (thesis 6.2, table 6.1).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from tfs_pattern_gen.core.fitness import (
    GENE_NAMES,
    FitnessConfig,
    FitnessResult,
    evaluate,
    load_bounds,
    load_config,
    objective_code,
    objective_names,
    scaled_to_leg,
)
from tfs_pattern_gen.core.fitness_3d import (
    FRONTAL_FEASIBILITY_NAMES,
    GENE_NAMES_3D,
    OBJECTIVE_NAMES_3D,
    Fitness3dConfig,
    Fitness3dResult,
    evaluate_3d,
    is_3d_objective,
    load_bounds_3d,
    load_config_3d,
    scaled_to_robot_3d,
)
from tfs_pattern_gen.core.ga import OptimResult, ProgressFn, ga_config_from_yaml, run_cmaes, run_ga
from tfs_pattern_gen.core.planned_frontal import Robot3dLike
from tfs_pattern_gen.core.planned_motion import RobotLike

OPTIMIZERS = ("cmaes", "ga")


@dataclass(frozen=True)
class PatternProblem:
    """What a run optimises: the objective (core.fitness.OBJECTIVES), targets and stride frequency."""

    objective: str
    step_length_m: float
    speed_m_s: float
    omega_h_rad_s: float
    slope_rad: float = 0.0
    weights: str | None = None  # weight section of config/gaofsf.yaml (e.g. op2_down)
    speed_after_m_s: float | None = None  # V_B2 after X = 0 (Category 2, table 4.4); None: = speed_m_s

    def config(self, robot: RobotLike) -> FitnessConfig:
        """The objective's config, its length limits scaled to the robot's leg (core.fitness.scaled_to_leg)."""
        cfg = load_config(self.objective, section=self.weights, step_length_m=self.step_length_m,
                          speed_m_s=self.speed_m_s, speed_after_m_s=self.speed_after_m_s)
        return scaled_to_leg(cfg, robot.thigh.length_m + robot.shank.length_m)

    @property
    def is_3d(self) -> bool:
        """A 3D objective: 24 genes, f4 (core.fitness_3d)."""
        return is_3d_objective(self.objective)

    def config_3d(self, robot: RobotLike) -> Fitness3dConfig:
        """`config` of a 3D objective: table 6.1's section (or ``weights``) with its frontal block."""
        cfg = load_config_3d(self.objective, section=self.weights, step_length_m=self.step_length_m,
                             speed_m_s=self.speed_m_s, speed_after_m_s=self.speed_after_m_s)
        if getattr(robot, "frontal", None) is None:
            raise ValueError(f"objective {self.objective} needs a 3D robot (model: 3d)")
        return scaled_to_robot_3d(cfg, cast(Robot3dLike, robot))


@dataclass(frozen=True)
class PatternRun:
    """A finished run: the optimiser's history and the best chromosome's fitness terms."""

    result: OptimResult
    best: FitnessResult | Fitness3dResult
    config: FitnessConfig | Fitness3dConfig
    pop_size: int
    generations: int

    @property
    def chromosome(self) -> np.ndarray:
        return self.result.best_x


def optimise_pattern(robot: RobotLike, problem: PatternProblem, optimizer: str = "cmaes",
                     pop_size: int | None = None, generations: int | None = None, seed: int = 0,
                     progress: ProgressFn | None = None) -> PatternRun:
    """Run the GA (the thesis's) or CMA-ES on ``problem``; deterministic for a seed."""
    if optimizer not in OPTIMIZERS:
        raise ValueError(f"optimizer must be one of {OPTIMIZERS}, got {optimizer!r}")
    if problem.is_3d:
        return _optimise_3d(robot, problem, optimizer, pop_size, generations, seed, progress)
    ga_cfg = ga_config_from_yaml(objective_code=objective_code(problem.objective), pop_size=pop_size,
                                 generations=generations)
    cfg = problem.config(robot)
    bounds = load_bounds(problem.objective, problem.omega_h_rad_s)
    omega, slope = problem.omega_h_rad_s, problem.slope_rad

    def fitness_fn(pop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        res = evaluate(pop, omega, robot, slope, cfg)
        return res.fitness, res.penalty

    result = _search(fitness_fn, bounds, ga_cfg, optimizer, seed, progress)
    best = evaluate(result.best_x, omega, robot, slope, cfg)
    return PatternRun(result, best, cfg, ga_cfg.pop_size, ga_cfg.generations)


def _search(fitness_fn: Any, bounds: Any, ga_cfg: Any, optimizer: str, seed: int,
            progress: ProgressFn | None) -> Any:
    """The GA or CMA-ES over ``bounds`` with ``ga_cfg``'s population and generations."""
    if optimizer == "ga":
        return run_ga(fitness_fn, bounds.lower, bounds.upper, ga_cfg, np.random.default_rng(seed), progress)
    return run_cmaes(fitness_fn, bounds.lower, bounds.upper, ga_cfg.pop_size, ga_cfg.generations, seed, progress)


def _optimise_3d(robot: RobotLike, problem: PatternProblem, optimizer: str, pop_size: int | None,
                 generations: int | None, seed: int, progress: ProgressFn | None) -> PatternRun:
    """`optimise_pattern` for a 3D objective: table 6.1's GA set-up on the 24 genes."""
    if getattr(robot, "frontal", None) is None:
        raise ValueError(f"objective {problem.objective} needs a 3D robot (model: 3d)")
    robot3 = cast(Robot3dLike, robot)
    ga_cfg = ga_config_from_yaml(objective_code="op2_3d", pop_size=pop_size, generations=generations)
    cfg = problem.config_3d(robot)
    bounds = load_bounds_3d(problem.objective, problem.omega_h_rad_s)
    omega, slope = problem.omega_h_rad_s, problem.slope_rad

    def fitness_fn(pop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        res = evaluate_3d(pop, omega, robot3, slope, cfg)
        return res.fitness, res.penalty

    result = _search(fitness_fn, bounds, ga_cfg, optimizer, seed, progress)
    best = evaluate_3d(result.best_x, omega, robot3, slope, cfg)
    return PatternRun(result, best, cfg, ga_cfg.pop_size, ga_cfg.generations)


def pattern_record(run: PatternRun, problem: PatternProblem, name: str, robot_name: str, terrain: str,
                   source: str, command: str) -> dict[str, Any]:
    """The pattern file's fields (core.pattern_file) for a run."""
    best, cfg = run.best, run.config
    is_3d = isinstance(best, Fitness3dResult)
    f_names = OBJECTIVE_NAMES_3D if is_3d else objective_names(best.f.shape[1])
    extra: dict[str, Any] = {}
    if isinstance(best, Fitness3dResult):  # the frontal feasibility terms (core.fitness_3d)
        extra["frontal_terms"] = dict(zip(FRONTAL_FEASIBILITY_NAMES, (float(v) for v in best.frontal_feasibility[0]),
                                          strict=True))
    return {
        "name": name,
        "source": source,
        "command": command,
        "robot": robot_name,
        "terrain": terrain,
        "slope_rad": float(problem.slope_rad),
        "objective": problem.objective,
        "weights": problem.weights,
        "omega_h_rad_s": float(problem.omega_h_rad_s),
        "chromosome": [round(float(v), 6) for v in run.chromosome],
        "genes": list(GENE_NAMES_3D if is_3d else GENE_NAMES),
        "target_step_length_m": problem.step_length_m,
        "target_speed_m_s": problem.speed_m_s,
        **({} if problem.speed_after_m_s is None else {"target_speed_after_m_s": problem.speed_after_m_s}),
        "fitness": float(best.fitness[0]),
        "objective_value": float(best.objective[0]),
        "penalty": float(best.penalty[0]),
        "f": dict(zip(f_names, (float(v) for v in best.f[0]), strict=True)),
        "s": {f"s{i + 1}": float(v) for i, v in enumerate(best.s[0])},
        **extra,
        "weights_w": list(cfg.w),
        "weights_p": list(cfg.p),
        "c_max": cfg.c_max,
        "step_length_m": float(best.step_length_m[0]),
        "touchdown_error_s": float(best.touchdown_error_s[0]),
    }

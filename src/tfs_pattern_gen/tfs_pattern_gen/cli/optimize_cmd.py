"""``tfs optimize``: generate a basic walking pattern with the GAOFSF method (thesis 3.2-3.3)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from mujoco_bridge.cli.argtypes import positive_float
from tfs_pattern_gen.core.fitness import (
    FEASIBILITY_NAMES,
    OBJECTIVES,
    FitnessConfig,
    FitnessResult,
    evaluate,
    objective_names,
)
from tfs_pattern_gen.core.fitness_3d import (
    FRONTAL_FEASIBILITY_NAMES,
    OBJECTIVE_NAMES_3D,
    OBJECTIVES_3D,
    Fitness3dConfig,
    Fitness3dResult,
    evaluate_3d,
    is_3d_objective,
    objective_3d,
    plan_3d,
)
from tfs_pattern_gen.core.ga import OptimResult
from tfs_pattern_gen.core.natural_frequency import estimate_natural_frequency
from tfs_pattern_gen.core.optimise import OPTIMIZERS, PatternProblem, optimise_pattern, pattern_record
from tfs_pattern_gen.core.pattern_file import load_pattern, save_pattern

DEFAULT_OPTIMIZER = "cmaes"  # higher median best fitness than the GA at the same budget (README, Patterns)

THESIS_OMEGA_H = 4.36  # NUSBIP-I natural-frequency estimate (section 4.2)


def register(subparsers: Any) -> None:
    """Add the ``optimize`` command to the ``tfs`` parser."""
    p = subparsers.add_parser("optimize", help="GAOFSF pattern optimisation (GA or CMA-ES), or --evaluate one")
    p.add_argument("--evaluate", default=None, metavar="PATTERN",
                   help="print f_i, s_i and the fitness of a pattern (name or YAML) instead of optimising; "
                        "robot, terrain, omega_h and targets default to the pattern file's (a 3D pattern "
                        "without targets, e.g. x_hoap: its own planned step length and mean speed)")
    p.add_argument("--robot", default=None, help="robot name or YAML path (e.g. nusbip); required to optimise")
    p.add_argument("--terrain", default=None, help="flat, slope:DEG or profile:... (slope at x = 0 used)")
    p.add_argument("--objective", default=None, choices=OBJECTIVES + OBJECTIVES_3D,
                   help="op1 / op2: the thesis's fitness; *_walkable: the project's variant (README). On a 3D "
                        "robot (model: 3d, e.g. hoap1, nusbip3d) op2 is the 3D problem of thesis 6.2, op2_3d: 24 "
                        "genes [D1..D5, A, B, C, c_h, c_k, t1, t2] (eq 6.9), f1-f4 with table 6.1's weights "
                        "(core/fitness_3d.py); op1 is refused there, and op2_3d on a planar robot")
    p.add_argument("--step-length", type=positive_float, default=None, metavar="M", help="desired step length L0 (m)")
    p.add_argument("--speed", type=positive_float, default=None, metavar="M_S", help="desired average speed (m/s)")
    p.add_argument("--speed-after", type=positive_float, default=None, metavar="M_S",
                   help="op1: desired average speed after X = 0 (V_B2, Category 2, table 4.4); --speed is V_B1 "
                        "(default: the same)")
    p.add_argument("--omega-h", type=positive_float, default=None, metavar="W",
                   help="stride frequency (rad/s); default: the robot's natural frequency (thesis 4.2, "
                        f"core/natural_frequency.py; NUSBIP-I thesis value {THESIS_OMEGA_H})")
    p.add_argument("--optimizer", choices=OPTIMIZERS, default=DEFAULT_OPTIMIZER,
                   help=f"default {DEFAULT_OPTIMIZER} (README-numbers.md); ga = the thesis's GA")
    p.add_argument("--pop", type=int, default=None, help="population size (default 150, table 4.2)")
    p.add_argument("--gens", type=int, default=None, help="generations (default 250, table 4.2)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--weights", default=None, help="weights section of config/gaofsf.yaml (e.g. op2_down; on a 3D "
                   "robot a section with a frontal block, default op2_3d, table 6.1)")
    p.add_argument("--out", default=None, type=Path, metavar="PATTERN.yaml", help="required to optimise")
    p.add_argument("--json", type=Path, default=None, metavar="RUN.json")
    p.set_defaults(func=run)


def _plot(path: Path, result: OptimResult, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    gens = np.arange(len(result.history_best))
    ax.plot(gens, result.history_best, label="best fitness")
    ax.plot(gens, result.history_mean, label="mean fitness", alpha=0.7)
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _command_line(args: argparse.Namespace, pop: int, gens: int) -> str:
    """The ``tfs optimize`` command that reproduces this run (every option spelled out)."""
    parts = ["tfs optimize"]
    for key in ("robot", "terrain", "objective", "step_length", "speed", "speed_after", "omega_h", "optimizer",
                "pop", "gens", "seed", "weights"):
        value = {"pop": pop, "gens": gens}.get(key, getattr(args, key))
        if value is not None:
            parts.append(f"--{key.replace('_', '-')} {value}")
    parts.append(f"--out {args.out}")
    return " ".join(parts)


def _print_terms(res: FitnessResult, cfg: FitnessConfig) -> dict[str, Any]:
    """Each f_i, s_i with its weighted cost, the penalty and the fitness (eqs 3.12, 3.26, 3.27)."""
    rows: dict[str, Any] = {}
    print(f"{'term':<8}{'value':>12}{'weight':>9}{'cost':>10}")
    f_names = objective_names(res.f.shape[1])
    s_names = tuple(f"s{i + 1}" for i in range(res.s.shape[1]))
    for names, values, weights in ((f_names, res.f[0], cfg.w), (s_names, res.s[0], cfg.p)):
        for name, v, w in zip(names, values, weights, strict=True):
            rows[name] = {"value": float(v), "weight": float(w), "cost": float(v * w)}
            print(f"{name:<8}{v:>12.5g}{w:>9g}{v * w:>10.2f}")
    if res.feasibility is not None and any(cfg.p_feasibility):
        for name, v, w in zip(FEASIBILITY_NAMES, res.feasibility[0], cfg.p_feasibility, strict=False):
            rows[name] = {"value": float(v), "weight": float(w), "cost": float(v * w)}
            print(f"{name:<8}{v:>12.5g}{w:>9g}{v * w:>10.2f}")
    return _print_total(rows, res, cfg.c_max)


def _print_total(rows: dict[str, Any], res: Any, c_max: float) -> dict[str, Any]:
    """The fitness sum of a scored pattern (planar or 3D), printed and as the JSON's fields."""
    out = {"terms": rows, "objective_value": float(res.objective[0]), "penalty": float(res.penalty[0]),
           "fitness": float(res.fitness[0]), "c_max": c_max, "step_length_m": float(res.step_length_m[0]),
           "touchdown_error_s": float(res.touchdown_error_s[0])}
    print(f"f = sum w_i f_i = {out['objective_value']:.2f}   P = sum p_i s_i = {out['penalty']:.2f}   "
          f"fitness = C_max - f - P = {c_max:g} - {out['objective_value']:.2f} - {out['penalty']:.2f} "
          f"= {out['fitness']:.2f}")
    print(f"planned step {out['step_length_m']:.4f} m, touch-down {out['touchdown_error_s']:+.4f} s from t2")
    return out


def _resolve_objective(objective: str, robot_name: str, robot_is_3d: bool, source: str = "--objective",
                       field: str = "value") -> str:
    """The objective run on the robot: a 3D robot's op2 is op2_3d (f4, 24 genes); a planar objective
    on a 3D robot, or a 3D one on a planar robot, is a ConfigError (one line, exit 2)."""
    from mujoco_bridge.core.errors import ConfigError

    if robot_is_3d:
        try:
            return objective_3d(objective)
        except ValueError as exc:
            raise ConfigError(source, field, f"robot {robot_name} is 3D: {exc}") from exc
    if is_3d_objective(objective):
        raise ConfigError(source, field, f"{objective} is a 3D objective (f4, 24 genes) but robot "
                          f"{robot_name} is planar: use op2 (or a 3D robot: hoap1, nusbip3d)")
    return objective


def _print_terms_3d(res: Fitness3dResult, cfg: Fitness3dConfig) -> dict[str, Any]:
    """`_print_terms` of a 3D fitness: f1-f4 (f4 eq 3.19), s1-s5, the feasibility terms weighted."""
    rows: dict[str, Any] = {}
    print(f"{'term':<13}{'value':>12}{'weight':>9}{'cost':>10}")
    groups = [(OBJECTIVE_NAMES_3D, res.f[0], cfg.w), (tuple(f"s{i + 1}" for i in range(res.s.shape[1])), res.s[0],
                                                      cfg.p)]
    if any(cfg.sagittal.p_feasibility):
        groups.append((FEASIBILITY_NAMES, res.feasibility[0], cfg.sagittal.p_feasibility))
    if any(cfg.frontal.p_frontal):
        groups.append((FRONTAL_FEASIBILITY_NAMES, res.frontal_feasibility[0], cfg.frontal.p_frontal))
    for names, values, weights in groups:
        for name, v, w in zip(names, values, weights, strict=False):
            rows[name] = {"value": float(v), "weight": float(w), "cost": float(v * w)}
            print(f"{name:<13}{v:>12.5g}{w:>9g}{v * w:>10.2f}")
    return _print_total(rows, res, cfg.c_max)


def _frontal_summary(x: np.ndarray, omega: float, robot: Any, slope: float, cfg: Fitness3dConfig,
                     pf: Any) -> dict[str, float]:
    """The planned lateral motion of a 3D pattern in a few numbers (printed and returned)."""
    fp = pf.frontal
    plan, fr = plan_3d(x, omega, robot, slope, cfg.sagittal.n_samples, cfg.sagittal.extend, fp.r, fp.c, fp.halves)
    st = plan.in_step
    ts = plan.step_period_s
    inner = st & (plan.s > cfg.sagittal.switch_window * ts) & (plan.s < (1 - cfg.sagittal.switch_window) * ts)
    tau = fr.ankle_roll_torque[0, st]
    out = {
        "roll_max_rad": float(fr.roll[0, st].max()),
        "cg_y_min_m": float(fr.cg_y[0, st].min()), "cg_y_max_m": float(fr.cg_y[0, st].max()),
        "midline_y_m": -0.5 * fr.hip_spacing_m,
        "zmp_y_inner_min_m": float(fr.zmp_y[0, inner].min()), "zmp_y_inner_max_m": float(fr.zmp_y[0, inner].max()),
        "sole_half_width_m": fr.sole_half_width_m,
        "tau_ar_min_nm": float(tau.min()), "tau_ar_max_nm": float(tau.max()),
        "int_abs_tau_ar_nms": float(np.abs(tau).sum() * plan.dt), "int_tau_ar_nms": float(tau.sum() * plan.dt),
    }
    print(f"frontal: roll peak {out['roll_max_rad']:.4f} rad; lateral CG {out['cg_y_min_m']:+.4f} to "
          f"{out['cg_y_max_m']:+.4f} m from the stance ankle (midline {out['midline_y_m']:+.4f}); frontal ZMP "
          f"{out['zmp_y_inner_min_m']:+.4f} to {out['zmp_y_inner_max_m']:+.4f} m over the inner step (sole "
          f"+-{out['sole_half_width_m']:.4f}); tau_ar {out['tau_ar_min_nm']:+.3f} to {out['tau_ar_max_nm']:+.3f} N m, "
          f"int |tau_ar| dt {out['int_abs_tau_ar_nms']:.4f}, int tau_ar dt {out['int_tau_ar_nms']:+.4f} N m s")
    return out


def _planned_targets(x: np.ndarray, omega: float, robot: Any, slope: float) -> tuple[float, float]:
    """A 3D pattern's own planned step length and mean trunk speed over the step (targets it does not state)."""
    from tfs_pattern_gen.core.planned_motion import plan_step

    plan = plan_step(x[5:], omega, robot, slope)
    return float(plan.step_length_m[0]), float(plan.trunk_vel_x[0, plan.in_step].mean())


def _evaluate(args: argparse.Namespace) -> int:
    """``tfs optimize --evaluate PATTERN``: the fitness terms of one pattern."""
    from mujoco_bridge.core.errors import ConfigError
    from mujoco_bridge.core.robot import load_robot
    from mujoco_bridge.core.terrain import parse_terrain

    pf = load_pattern(args.evaluate)
    meta = pf.meta

    def pick(value: Any, key: str, default: Any = None, option: str | None = None) -> Any:
        chosen = value if value is not None else meta.get(key, default)
        if chosen is None:
            raise ConfigError(args.evaluate, key,
                              f"not in the pattern file: give {option or '--' + key.replace('_', '-')}")
        return chosen

    robot = load_robot(str(pick(args.robot, "robot", "nusbip")))
    terrain = str(pick(args.terrain, "terrain", "flat"))
    slope = parse_terrain(terrain).slope_at(0.0)
    objective = str(pick(args.objective, "objective", "op1"))
    if objective not in OBJECTIVES + OBJECTIVES_3D:
        raise ConfigError(args.evaluate, "objective", f"must be one of {', '.join(OBJECTIVES + OBJECTIVES_3D)}, "
                          f"got {objective!r}")
    if robot.is_3d or pf.is_3d:
        return _evaluate_3d(args, pf, robot, terrain, slope, objective)
    _resolve_objective(objective, robot.name, False)  # a 3D objective on a planar robot: refused
    omega = float(args.omega_h if args.omega_h is not None else pf.pattern.omega_h_rad_s)
    after = args.speed_after if args.speed_after is not None else meta.get("target_speed_after_m_s")
    problem = PatternProblem(objective, float(pick(args.step_length, "target_step_length_m", option="--step-length")),
                             float(pick(args.speed, "target_speed_m_s", option="--speed")), omega, slope,
                             args.weights or meta.get("weights"), None if after is None else float(after))
    cfg = problem.config(robot)
    print(f"pattern {pf.name} on {robot.name}, {terrain}, objective {objective}, omega_h {omega:g} rad/s, "
          f"target {cfg.step_length_m:g} m at {cfg.speed_m_s:g} m/s")
    out = _print_terms(evaluate(pf.pattern.chromosome, omega, robot, slope, cfg), cfg)
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"pattern": pf.name, "objective": objective, **out}, indent=2),
                             encoding="utf-8")
    return 0


def _evaluate_3d(args: argparse.Namespace, pf: Any, robot: Any, terrain: str, slope: float, objective: str) -> int:
    """`_evaluate` of a 3D pattern on a 3D robot: f1-f4 (thesis 6.2, table 6.1) and the frontal plan."""
    from mujoco_bridge.core.errors import ConfigError

    try:
        pf.check_robot(robot.name, robot.is_3d)
    except ValueError as exc:
        raise ConfigError(args.evaluate, "robot", str(exc)) from exc
    objective = _resolve_objective(objective, robot.name, True, *((args.evaluate, "objective") if args.objective
                                                                  is None else ("--objective", "value")))
    omega = float(args.omega_h if args.omega_h is not None else pf.pattern.omega_h_rad_s)
    x = np.concatenate([np.asarray(pf.frontal.d, dtype=float), pf.pattern.chromosome])
    own_length, own_speed = _planned_targets(x, omega, robot, slope)
    length = args.step_length if args.step_length is not None else pf.meta.get("target_step_length_m")
    speed = args.speed if args.speed is not None else pf.meta.get("target_speed_m_s")
    note = ""
    if length is None or speed is None:  # x_HOAP: eq 6.9 comes with no targets
        note = " (not in the pattern file: its own planned " + " and ".join(
            n for n, v in (("step length", length), ("mean speed", speed)) if v is None) + ")"
        length = own_length if length is None else length
        speed = own_speed if speed is None else speed
    problem = PatternProblem(objective, float(length), float(speed), omega, slope,
                             args.weights or pf.meta.get("weights"))
    cfg = problem.config_3d(robot)
    fp = pf.frontal
    print(f"pattern {pf.name} on {robot.name}, {terrain}, objective {objective}, omega_h {omega:g} rad/s, "
          f"target {cfg.step_length_m:.4g} m at {cfg.speed_m_s:.4g} m/s{note}")
    res = evaluate_3d(x, omega, robot, slope, cfg, fp.r, fp.c, fp.halves)
    out = _print_terms_3d(res, cfg)
    out["frontal"] = _frontal_summary(x, omega, robot, slope, cfg, pf)
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"pattern": pf.name, "objective": objective, **out}, indent=2),
                             encoding="utf-8")
    return 0


def run(args: argparse.Namespace) -> int:
    """Run the optimisation; write the pattern YAML, its convergence plot and RUN.json."""
    from mujoco_bridge.core.errors import ConfigError
    from mujoco_bridge.core.robot import load_robot
    from mujoco_bridge.core.terrain import parse_terrain

    if args.evaluate is not None:
        return _evaluate(args)
    for key in ("robot", "terrain", "objective", "step_length", "speed", "out"):
        if getattr(args, key) is None:
            raise ConfigError(f"--{key.replace('_', '-')}", "value", "required to optimise (or give --evaluate)")
    robot = load_robot(args.robot)
    objective = _resolve_objective(args.objective, robot.name, robot.is_3d)
    terrain = parse_terrain(args.terrain)
    slope = terrain.slope_at(0.0)
    if not args.step_length > 0:
        raise ConfigError("--step-length", "value", "must be > 0")
    reach = 2.0 * (robot.thigh.length_m + robot.shank.length_m)
    if args.step_length >= reach:
        raise ConfigError("--step-length", "value", f"{args.step_length:g} m is beyond what {robot.name}'s legs "
                          f"reach (twice the leg length, {reach:.3f} m)")
    if not args.speed > 0:
        raise ConfigError("--speed", "value", "must be > 0")
    if args.omega_h is not None and not args.omega_h > 0:
        raise ConfigError("--omega-h", "value", "must be > 0")
    natural = estimate_natural_frequency(robot, args.step_length)
    omega = args.omega_h if args.omega_h is not None else natural.omega_h_rad_s
    omega_source = "--omega-h" if args.omega_h is not None else "natural frequency estimate (thesis 4.2)"
    print(
        f"natural frequency (rigid swing leg, half its pendulum period at {natural.amplitude_rad:.3f} rad): "
        f"step period {natural.natural_step_period_s:.3f} s, omega_h {natural.omega_h_rad_s:.3f} rad/s; "
        f"using omega_h {omega:.4f} rad/s ({omega_source}), pattern speed {args.step_length * omega / math.pi:.3f} m/s",
        file=sys.stderr,
    )
    problem = PatternProblem(objective, args.step_length, args.speed, omega, slope, args.weights,
                             args.speed_after)

    from mujoco_bridge.progress import Progress
    from tfs_pattern_gen.core.ga import ga_config_from_yaml

    bar = Progress(ga_config_from_yaml(generations=args.gens).generations, "optimize", "generation")

    def progress(g: int, best: float, mean: float, penalty: float) -> None:
        if not bar.terminal:  # the plain per-generation line, as in a log
            print(f"gen {g:4d}  best {best:9.2f}  mean {mean:9.2f}  penalty {penalty:8.3f}", file=sys.stderr)
            return
        bar.set_best(f"best {best:.2f}, penalty {penalty:.3f}")
        bar.update(max(0, g - bar.done))

    with bar:
        run = optimise_pattern(robot, problem, optimizer=args.optimizer, pop_size=args.pop,
                               generations=args.gens, seed=args.seed, progress=progress)
    result, best = run.result, run.best
    wall = result.wall_time_s
    td_err = float(best.touchdown_error_s[0])
    length = float(best.step_length_m[0])
    data = pattern_record(run, problem, args.out.stem, robot.name, args.terrain,
                          f"tfs optimize (GAOFSF {args.objective}, {args.optimizer}, seed {args.seed})",
                          _command_line(args, run.pop_size, run.generations))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    save_pattern(args.out, data)
    _plot(args.out.with_suffix(".png"), result, f"{args.objective} {args.optimizer} seed {args.seed}")
    run_info = {
        "fitness": float(best.fitness[0]),
        "penalty": float(best.penalty[0]),
        "step_length_m": length,
        "touchdown_error_s": td_err,
        "evaluations": result.evaluations,
        "wall_time_s": wall,
        "omega_h_rad_s": float(omega),
        "omega_h_source": omega_source,
        "natural_step_period_s": natural.natural_step_period_s,
        "natural_omega_h_rad_s": natural.omega_h_rad_s,
        "natural_amplitude_rad": natural.amplitude_rad,
        "optimizer": args.optimizer,
        "seed": args.seed,
        "pattern": str(args.out),
    }
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(run_info, indent=2), encoding="utf-8")
    print(
        f"fitness {run_info['fitness']:.2f}  penalty {run_info['penalty']:.4f}  step {length:.4f} m  "
        f"touch-down error {td_err:+.4f} s  evaluations {result.evaluations}  wall {wall:.1f} s",
        file=sys.stderr,
    )
    return 0

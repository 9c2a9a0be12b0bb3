"""``tfs fit ROBOT --out DIR``: pattern, gains and the v0 basin of a robot from its file alone (tfs_controller.fit)."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from mujoco_bridge.cli.argtypes import positive_float
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.progress import Progress
from mujoco_bridge.runner import add_runner_options, check_runner_args
from tfs_controller.fit import FitConfig, FitReport, Fitter, robot_file_with_gains
from tfs_pattern_gen.core.optimise import OPTIMIZERS
from tfs_pattern_gen.core.pattern_file import save_pattern

WALK_KEYS = ("fell", "fall_time_s", "steps", "mean_speed_mps", "step_length_m", "step_period_s",
             "limit_cycle_period_steps", "trunk_pitch_max_abs_rad", "velocity_min_phase")


def _progress_bars() -> Callable[[str, int], Callable[[], None]]:
    """One progress bar (plain lines off a terminal) per stage: runs or walks done, time left."""
    def stage(name: str, total: int) -> Callable[[], None]:
        bar = Progress(total, f"fit {name}", "run" if name == "pattern" else "walk")

        def tick() -> None:
            bar.update()
            if bar.done >= total:
                bar.close()
        return tick
    return stage


def _log(text: str) -> None:
    print(f"tfs fit: {text}", file=sys.stderr, flush=True)


def _report_lines(rep: FitReport) -> list[str]:
    lines = [f"robot {rep.robot}: targets step {rep.targets.step_length_m:.3f} m at {rep.targets.speed_mps:.3f} m/s, "
             f"omega_h {rep.targets.omega_h_rad_s:.3f} rad/s ({rep.targets.source})"]
    for c in rep.candidates:
        walked = sum(not r["fell"] for r in c.screen)
        mark = " <- chosen" if c is rep.chosen else ""
        lines.append(f"  candidate seed {c.seed}: fitness {c.record['fitness']:.1f}, "
                     f"penalty {c.record['penalty']:.3f}, planned {c.planned_speed_mps:.3f} m/s, "
                     f"screen {c.screen_score:.2f} ({walked}/{len(c.screen)} walked){mark}")
    lines.append(f"  gains: {rep.gain_source}")
    if rep.basin:
        cells = " ".join(f"{r['v0_mps']:.2f}:{'F' if r['fell'] else r['limit_cycle_period_steps'] or '-'}"
                         for r in rep.basin)
        lines.append(f"  basin (v0:cycle, F fell): {cells}")
    lines.append(f"  converging v0: {rep.converging_v0_mps}, chosen v0: {rep.v0_mps}")
    return lines


def _fit(args: argparse.Namespace) -> int:
    for name in ("step_length", "speed"):
        value = getattr(args, name)
        if value is not None and not value > 0:
            raise ConfigError(f"--{name.replace('_', '-')}", "value", f"must be > 0, got {value}")
    for name in ("candidates", "workers", "pop", "gens"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise ConfigError(f"--{name}", "value", f"must be >= 1, got {value}")
    if not args.gain_budget_s >= 0:
        raise ConfigError("--gain-budget-s", "value", f"must be >= 0, got {args.gain_budget_s}")
    check_runner_args(args.backend, args.workers, args.address)
    cfg = FitConfig(terrain=args.terrain, step_length_m=args.step_length, speed_mps=args.speed, seed=args.seed,
                    optimizer=args.optimizer, candidates=args.candidates, workers=args.workers,
                    pop_size=args.pop, generations=args.gens, gain_budget_s=args.gain_budget_s,
                    backend=args.backend, address=args.address)
    fitter = Fitter(args.robot, cfg, _progress_bars(), _log)  # a malformed robot file: ConfigError, exit 2
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    rep = fitter.run(out)
    robot_file, pattern_file = out / "robot.yaml", out / "pattern.yaml"
    if rep.chosen is not None:
        robot_file.write_text(yaml.safe_dump(robot_file_with_gains(args.robot, rep.gains, rep.gain_source),
                                             sort_keys=False), encoding="utf-8")
        record = dict(rep.chosen.record, name="pattern", robot=str(robot_file))
        save_pattern(pattern_file, record)
    for line in _report_lines(rep):
        print(line)
    result: dict[str, Any] = {
        "ok": rep.ok, "robot_file": str(robot_file), "pattern_file": str(pattern_file),
        "omega_h_rad_s": rep.targets.omega_h_rad_s, "step_length_m": rep.targets.step_length_m,
        "speed_mps": rep.targets.speed_mps, "planned_speed_mps": rep.chosen.planned_speed_mps if rep.chosen else None,
        "v0_mps": rep.v0_mps, "converging_v0_mps": rep.converging_v0_mps, "gain_source": rep.gain_source,
        "candidates": [{"seed": c.seed, "fitness": c.record["fitness"], "penalty": c.record["penalty"],
                        "screen_score": c.screen_score, "screen": c.screen} for c in rep.candidates],
        "basin": rep.basin, "reason": rep.reason, "walk": None,
    }
    status = 0
    if rep.ok and rep.v0_mps is not None:
        from tfs_controller.cli.walk_cmd import walk_once

        summary = walk_once(str(robot_file), args.terrain, str(pattern_file), rep.v0_mps, cfg.walk_duration_s, [],
                            args.seed, out / "walk")
        result["walk"] = {k: summary[k] for k in WALK_KEYS}
        print("  walk from v0 {:.2f}: {}".format(rep.v0_mps, ", ".join(f"{k} {summary[k]}" for k in WALK_KEYS)))
        print(f"robot file: {robot_file}\npattern file: {pattern_file}")
    else:
        print(f"tfs fit: could not make {rep.robot} walk: {rep.reason}", file=sys.stderr)
        status = 1
    result["wall_time_s"] = rep.wall_time_s
    print(f"wall time {rep.wall_time_s:.0f} s (before the final recorded walk)")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(result, indent=2), encoding="utf-8")
    return status


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("fit", help="bring up a robot from its file: natural frequency, pattern, gains, v0 basin")
    p.add_argument("robot", help="robot name or YAML path")
    p.add_argument("--terrain", default="flat", help='"flat" or "slope:DEG" (default flat)')
    p.add_argument("--speed", type=positive_float, default=None, metavar="M_S",
                   help="target speed (default: step x omega / pi)")
    p.add_argument("--step-length", type=positive_float, default=None, metavar="M",
                   help="target step length (default: 0.55 x leg length, as x_sym's on NUSBIP-I)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--optimizer", choices=OPTIMIZERS, default="cmaes", help="cmaes (default) or ga (the thesis's)")
    p.add_argument("--candidates", type=int, default=6, help="pattern optimisations screened by walking (default 6)")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    add_runner_options(p)
    p.add_argument("--pop", type=int, default=None, help="optimiser population (default 150, table 4.2)")
    p.add_argument("--gens", type=int, default=None, help="optimiser generations (default 250)")
    p.add_argument("--gain-budget-s", type=positive_float, default=300.0, metavar="S",
                   help="wall time for the gain search when the rule's gains do not walk (default 300)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="writes DIR/robot.yaml, DIR/pattern.yaml")
    p.add_argument("--json", type=Path, default=None, metavar="F")
    p.set_defaults(func=_fit)

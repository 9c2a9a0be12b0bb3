"""``tfs frontal``: search a basic frontal pattern (thesis 6.3.1) and write it as a pattern file.

The search (tfs_controller.frontal_search) fits eq 6.11's (c1, R1, c2) so that the first step
ends in the lateral state it began with; the file it writes is the input pattern with
``frontal: {c1, R1, c2}``, walkable with ``tfs walk --pattern FILE``.

``--strategy damping`` (thesis 7.1-7.2): the same for strategy 2, fitting R_y, k_d and the start
roll rate at ``--phi``; the file carries ``frontal: {damping: {R_y, phi, k_d}}`` and the start
(``start_roll_rate_rad_s``, to give ``tfs walk`` as ``--start-roll-rate``).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from mujoco_bridge.cli.argtypes import finite_float, positive_float
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.frontal_search import StepOutcome, first_step, search_basic_frontal, search_damping
from tfs_controller.initial_state_3d import THESIS_ROLL_RATE_RAD_S, LateralStart, natural_roll_rate_rad_s
from tfs_pattern_gen.core.pattern_file import load_pattern, save_pattern
from tfs_pattern_gen.pattern_gen_params import ONLINE_PARAMS


def _print_outcome(o: StepOutcome, check_steps: int, steps_walked: int) -> None:
    """The first step's start and end lateral state, and how far the pattern walks unadjusted."""
    e_pos, e_vel = o.relative_errors()
    print(f"start:  offset {o.start.offset_m:.4f} m, velocity {o.start.velocity_m_s:.4f} m/s")
    if o.end is not None:
        print(f"end of step 1: offset {o.end.offset_m:.4f} m, velocity {o.end.velocity_m_s:.4f} m/s "
              f"(errors {100 * e_pos:.1f} % and {100 * e_vel:.1f} %)")
    else:
        print("end of step 1: none (the first step failed)")
    print(f"steps walked with it unadjusted (of {check_steps}): {steps_walked}")


_ONLINE = {spec.name: spec for spec in ONLINE_PARAMS}


def _speed_options(args: argparse.Namespace) -> str:
    return ("" if args.omega_h is None else f" --omega-h {args.omega_h:g}") + (
        "" if args.step_scale is None else f" --step-scale {args.step_scale:g}")


def load_at_speed(args: argparse.Namespace) -> Any:
    """The pattern file, at ``--omega-h`` (t1, t2 kept as fractions of Ts, as an online change keeps
    them) and ``--step-scale`` (R_I = R_II) when given: the basic pattern of another speed
    (variable-speed walking, thesis 6.4, 7.3)."""
    pf = load_pattern(args.pattern)
    changes: dict[str, float] = {}
    for option, value, keys in (("--omega-h", args.omega_h, ("omega_h_rad_s",)),
                                ("--step-scale", args.step_scale, ("R_I", "R_II"))):
        if value is None:
            continue
        spec = _ONLINE[keys[0]]  # the range /tfs_pattern_gen takes online
        low, high = float(spec.low or 0.0), float(spec.high or 0.0)
        unit = f" {spec.unit}" if spec.unit else ""
        if not low <= value <= high:
            raise ValueError(f"{option} must be within {low:g} .. {high:g}{unit}, got {value:g}")
        changes.update(dict.fromkeys(keys, value))
    return replace(pf, pattern=pf.pattern.with_changes(**changes)) if changes else pf


def _scales(pattern: Any) -> dict[str, float]:
    """The pattern's step-length scales, when not 1 (the search walked with them, so its file keeps them)."""
    return {k: float(getattr(pattern, k)) for k in ("R_I", "R_II") if getattr(pattern, k) != 1.0}


def _record(args: argparse.Namespace, robot: Any, terrain: Any, pf: Any, strategy_options: str,
            search_options: str, frontal: dict[str, Any], start: dict[str, float]) -> dict[str, Any]:
    """The pattern file a search writes: its frontal part, its start, and the command that made it."""
    assert pf.frontal is not None
    return {
        "name": args.out.stem,
        "source": f"tfs frontal {strategy_options}--robot {args.robot} --pattern {args.pattern}{_speed_options(args)} "
                  f"--v0 {args.v0} "
                  f"{search_options}--seed {args.seed} --generations {args.generations}"
                  + ("" if args.start is None else " --start " + " ".join(f"{v:g}" for v in args.start)),
        "robot": robot.name, "terrain": terrain.spec, "omega_h_rad_s": pf.pattern.omega_h_rad_s,
        **_scales(pf.pattern),
        "frontal": frontal,
        # t1, t2 in seconds at the omega_h written beside them (a --omega-h search keeps them as fractions of Ts)
        "chromosome": [float(v) for v in (*pf.frontal.d, *pf.pattern.effective_chromosome())],
        "start_v0_mps": args.v0, **start,
    }


def _write(args: argparse.Namespace, record: dict[str, Any], summary: dict[str, Any], o: StepOutcome,
           result: Any, steps_walked: int, wall_s: float) -> int:
    """Save the pattern file, the JSON summary (with the search's common figures); exit 0 when the
    first step's errors are within the tolerance."""
    e_pos, e_vel = o.relative_errors()
    out: Path = args.out
    out.parent.mkdir(parents=True, exist_ok=True)
    save_pattern(out, record)
    print(f"pattern: {out}")
    if args.json:
        summary = {**summary, "start": vars(o.start), "end": None if o.end is None else vars(o.end),
                   "offset_error": e_pos, "velocity_error": e_vel, "evaluations": result.evaluations,
                   "steps_walked": steps_walked, "wall_time_s": wall_s, "history": result.history}
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(summary, indent=2))
    return 0 if max(e_pos, e_vel) <= args.tolerance else 1


def _run(args: argparse.Namespace) -> int:
    if args.strategy == "damping":
        return _run_damping(args)
    try:
        robot = load_robot(args.robot)
        pf = load_at_speed(args)
        pf.check_robot(robot.name, robot.is_3d)
        rate = args.start_roll_rate
        if rate is None:
            rate = natural_roll_rate_rad_s(robot, math.pi / pf.pattern.omega_h_rad_s)
        lateral = LateralStart(args.start_hip_roll, rate)
    except (ConfigError, ValueError) as err:
        print(f"tfs frontal: {err}", file=sys.stderr)
        return 2
    assert pf.frontal is not None  # check_robot: a 3D robot has a 3D pattern
    terrain = parse_terrain(args.terrain)
    t0 = time.perf_counter()
    result = search_basic_frontal(robot, terrain, pf.pattern, pf.frontal, args.v0, lateral, seed=args.seed,
                                  generations=args.generations, start=args.start)
    wall = time.perf_counter() - t0
    c1, r1, c2 = result.halves
    check = first_step(robot, terrain, pf.pattern, pf.frontal.with_halves(c1, r1, c2), args.v0, lateral,
                       steps=args.check_steps)
    o = result.outcome
    print(f"basic frontal pattern (eq 6.11): c1 {c1:.4f} rad, R1 {r1:.4f}, c2 {c2:.4f} rad "
          f"(R2 {pf.frontal.with_halves(c1, r1, c2).r2:.4f})")
    _print_outcome(o, args.check_steps, check.steps_walked)
    print(f"{result.evaluations} one-step walks in {wall:.1f} s")
    record = _record(args, robot, terrain, pf, "", f"--start-roll-rate {lateral.hip_roll_rate_rad_s:.4f} ",
                     {"c1": round(c1, 6), "R1": round(r1, 6), "c2": round(c2, 6)},
                     {"start_roll_rate_rad_s": lateral.hip_roll_rate_rad_s})
    summary = {"c1": c1, "R1": r1, "c2": c2}
    return _write(args, record, summary, o, result, check.steps_walked, wall)


def _run_damping(args: argparse.Namespace) -> int:
    try:
        robot = load_robot(args.robot)
        pf = load_at_speed(args)
        pf.check_robot(robot.name, robot.is_3d)
        if not math.isfinite(args.phi) or abs(args.phi) > 1.0:
            raise ValueError(f"--phi must be within +-1 m/s, got {args.phi}")
    except (ConfigError, ValueError) as err:
        print(f"tfs frontal: {err}", file=sys.stderr)
        return 2
    assert pf.frontal is not None  # check_robot: a 3D robot has a 3D pattern
    terrain = parse_terrain(args.terrain)
    t0 = time.perf_counter()
    start = None if args.start is None else tuple(args.start)
    result = search_damping(robot, terrain, pf.pattern, pf.frontal, args.v0, args.start_hip_roll, args.phi,
                            seed=args.seed, generations=args.generations, start=start,  # type: ignore[arg-type]
                            match_steps=args.match_steps)
    wall = time.perf_counter() - t0
    dp, lateral = result.damping, result.lateral
    frontal = pf.frontal.with_damping(dp)
    check = first_step(robot, terrain, pf.pattern, frontal, args.v0, lateral, steps=args.check_steps)
    o = result.outcome
    print(f"basic damping pattern (eqs 7.1-7.3): R_y {dp.r_y_m:.5f} m, phi {dp.phi_m_s:.4f} m/s, "
          f"k_d {dp.k_d_nm_s_m:.4f} N m s/m; start roll rate {lateral.hip_roll_rate_rad_s:.4f} rad/s")
    _print_outcome(o, args.check_steps, check.steps_walked)
    print(f"{result.evaluations} walks of {args.match_steps} step(s) in {wall:.1f} s")
    halves = {} if pf.frontal.halves is None else dict(zip(("c1", "R1", "c2"), pf.frontal.halves, strict=True))
    record = _record(args, robot, terrain, pf, "--strategy damping ",
                     f"--phi {args.phi:g} --match-steps {args.match_steps} ",
                     {**halves, "damping": {"R_y": round(dp.r_y_m, 6), "phi": round(dp.phi_m_s, 6),
                                            "k_d": round(dp.k_d_nm_s_m, 6)}},
                     {"start_hip_roll_rad": lateral.hip_roll_rad,
                      "start_roll_rate_rad_s": round(lateral.hip_roll_rate_rad_s, 6)})
    summary = {"R_y_m": dp.r_y_m, "phi_m_s": dp.phi_m_s, "k_d_nm_s_m": dp.k_d_nm_s_m,
               "start_roll_rate_rad_s": lateral.hip_roll_rate_rad_s}
    return _write(args, record, summary, o, result, check.steps_walked, wall)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("frontal", help="search a basic frontal pattern (eq 6.11: c1, R1, c2; or strategy 2's "
                       "damping R_y, k_d, start) for a 3D robot")
    p.add_argument("--strategy", choices=("c1", "damping"), default="c1",
                   help="c1: eq 6.11's (c1, R1, c2), thesis 6.3 (default); damping: strategy 2, eqs 7.1-7.3 "
                        "(R_y, k_d and the start roll rate at --phi)")
    p.add_argument("--phi", type=finite_float, default=0.0, metavar="M_S",
                   help="damping: eq 7.1's phi to fit the rest at, m/s (default 0)")
    p.add_argument("--match-steps", type=int, default=1, metavar="N",
                   help="damping: match the start at each of the first N touch-downs (default 1, the thesis's)")
    p.add_argument("--robot", default="hoap1", help="a 3D robot (default hoap1)")
    p.add_argument("--pattern", default="hoap1_fit", help="a 3D pattern: its D1 and sagittal part are kept")
    p.add_argument("--omega-h", type=finite_float, default=None, metavar="RAD_S",
                   help="search at this stride frequency (t1, t2 kept as fractions of Ts): a basic pattern of "
                        "another speed (default the pattern's)")
    p.add_argument("--step-scale", type=finite_float, default=None, metavar="R",
                   help="search at R_I = R_II = R (default the pattern's)")
    p.add_argument("--terrain", default="flat")
    p.add_argument("--v0", type=finite_float, default=0.3, help="initial forward speed, m/s (default 0.3)")
    p.add_argument("--start-hip-roll", type=finite_float, default=0.0, metavar="RAD")
    p.add_argument("--start-roll-rate", type=finite_float, default=None, metavar="RAD_S",
                   help="lateral start (default: the robot's natural rate, initial_state_3d; the thesis's "
                        f"HOAP-I start is {THESIS_ROLL_RATE_RAD_S})")
    p.add_argument("--generations", type=int, default=25, help="CMA-ES generations of 8 (default 25)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--start", type=finite_float, nargs=3, metavar=("C1", "R1", "C2"),
                   help="start the search here, with a smaller step (default: c1 0, R1 1, c2 0; damping: "
                        "R_y m, k_d N m s/m, roll rate rad/s, default from the robot's natural roll rate)")
    p.add_argument("--check-steps", type=int, default=20, help="steps to try the result for (default 20)")
    p.add_argument("--tolerance", type=positive_float, default=0.1,
                   help="exit 1 unless both end errors are within this fraction (default 0.1)")
    p.add_argument("--out", type=Path, required=True, help="pattern file to write")
    p.add_argument("--json", type=Path, help="also write the search's figures as JSON")
    p.set_defaults(func=_run)

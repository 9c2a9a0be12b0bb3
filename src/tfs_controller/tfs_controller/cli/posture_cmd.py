"""``tfs posture PATTERN --slope DEG``: the pattern's c_h, c_k for a slope, searched by walking (thesis 5.3).

Writes a copy of the pattern file whose ``c_h`` / ``c_k`` fields hold the
chosen posture (the GA's chromosome stays as it was, so the file still says
what the optimiser planned) and a ``posture`` block with the command, the
grid and the chosen cell. See tfs_controller.posture_search for the rule.
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import sys
from pathlib import Path
from typing import Any

from mujoco_bridge.cli.argtypes import finite_float, positive_float
from mujoco_bridge.runner import add_runner_options, check_runner_args
from tfs_controller.posture_search import PostureGrid, PostureResult, search_posture
from tfs_pattern_gen.core.tfs import I_CH, I_CK

#: argparse reads "-0.3:..." after a space as an option, so a negative FIRST needs "--c-h=FIRST:...".
EQUALS_FORM = "write it with '=' (--c-h=-0.3:0.15:0.025), as a negative FIRST read after a space is taken for an option"


def grid_triple(text: str) -> tuple[float, float, float]:
    try:
        first, last, step = (float(v) for v in text.split(":"))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected FIRST:LAST:STEP, got {text!r}") from exc
    return first, last, step


def format_triple(t: tuple[float, float, float]) -> str:
    """FIRST:LAST:STEP, as grid_triple reads it back."""
    return ":".join(f"{v:g}" for v in t)


def print_grid(res: PostureResult, grid: PostureGrid) -> None:
    """One row per c_h, one column per c_k: W walks from every v0, '.' does not; * the chosen cell."""
    by = {(c.c_h, c.c_k): c for c in res.cells}
    print("c_h \\ c_k " + " ".join(f"{k:>5.2f}" for k in grid.c_k))
    for h in grid.c_h:
        marks = []
        for k in grid.c_k:
            c = by[(h, k)]
            mark = "*" if res.chosen is c else ("W" if c.walks else ".")
            marks.append(f"{mark:>5}")
        print(f"{h:+9.3f} " + " ".join(marks))


def _command(args: argparse.Namespace) -> str:
    """The command line that reproduces this search (written into the pattern file)."""
    parts = ["tfs posture", shlex.quote(args.pattern), f"--slope {args.slope:g}", f"--robot {shlex.quote(args.robot)}",
             f"--c-h={format_triple(args.c_h)}", f"--c-k={format_triple(args.c_k)}", f"--v0s {args.v0s}",
             f"--duration {args.duration:g}"]
    if args.target_speed is not None:
        parts.append(f"--target-speed {args.target_speed:g}")
    if args.step_scale is not None:
        parts.append(f"--step-scale {args.step_scale:g}")
    if args.omega_h is not None:
        parts.append(f"--omega-h {args.omega_h:g}")
    if args.min_step_length is not None:
        parts.append(f"--min-step-length {args.min_step_length:g}")
    if args.converged:
        parts.append("--converged")
    if args.out:
        parts.append(f"--out {shlex.quote(str(args.out))}")
    return " ".join(parts)


def _run(args: argparse.Namespace) -> int:
    from tfs_pattern_gen.core.pattern_file import load_pattern, save_pattern

    check_runner_args(args.backend, args.workers, args.address)
    pf = load_pattern(args.pattern)
    target = args.target_speed if args.target_speed is not None else float(pf.meta.get("target_speed_m_s", 0.45))
    grid = PostureGrid.spanning(args.c_h, args.c_k)
    v0s = [float(v) for v in args.v0s.split(",")]
    planned = (float(pf.pattern.chromosome[I_CH]), float(pf.pattern.chromosome[I_CK]))
    res = search_posture(args.robot, args.pattern, args.slope, grid, v0s, args.duration, target, planned,
                         args.workers, args.backend, args.address, args.step_scale, args.min_step_length,
                         args.omega_h, args.converged)
    print_grid(res, grid)
    if res.chosen is None:
        steps = "" if args.min_step_length is None else f" with steps of at least {args.min_step_length:g} m"
        print(f"no (c_h, c_k) in the grid walks {args.duration:g} s from every v0 {v0s}{steps}", file=sys.stderr)
        return 1
    c = res.chosen
    print(f"chosen c_h {c.c_h:+.3f} c_k {c.c_k:.3f} (neighbours walk: {res.robust}); mean speed "
          f"{c.mean_speed_mps:.3f} m/s, step {c.step_length_m:.3f} m, steps {c.steps}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(res.as_dict(), indent=1))
    if args.out:
        data: dict[str, Any] = {"name": args.out.stem if args.name is None else args.name}
        data.update({k: v for k, v in pf.meta.items() if k not in ("name", "posture")})
        pattern = pf.pattern if args.omega_h is None else pf.pattern.with_changes(omega_h_rad_s=args.omega_h)
        # At a new omega_h the file's t1, t2 are the pattern's at it (TfsPattern keeps them as
        # fractions of Ts); the posture genes stay the planned ones, c_h / c_k override them.
        chromosome = pattern.effective_chromosome()
        chromosome[[I_CH, I_CK]] = pf.pattern.chromosome[[I_CH, I_CK]]
        data.update(chromosome=[float(v) for v in chromosome],
                    omega_h_rad_s=float(pattern.omega_h_rad_s), c_h=c.c_h, c_k=c.c_k)
        # The slope the cells walked (a flat pattern postured for a slope walks it with this slope).
        data.update(terrain="flat" if args.slope == 0 else f"slope:{args.slope:g}",
                    slope_rad=math.radians(args.slope))
        r_i, r_ii = ((args.step_scale, args.step_scale) if args.step_scale is not None
                     else (pf.pattern.R_I, pf.pattern.R_II))
        if (r_i, r_ii) != (1.0, 1.0):
            data.update(R_I=float(r_i), R_II=float(r_ii))
        data["posture"] = {
            "command": _command(args),
            "planned_c_h": planned[0], "planned_c_k": planned[1],
            "slope_deg": args.slope, "v0_mps": v0s, "duration_s": args.duration, "target_speed_m_s": target,
            "min_step_length_m": args.min_step_length, "converged": args.converged,
            "robust": res.robust, "mean_speed_mps": round(c.mean_speed_mps, 4),
            "step_length_m": None if c.step_length_m is None else round(c.step_length_m, 4),
            "walking_cells": sum(x.walks for x in res.cells), "cells": len(res.cells)}
        args.out.parent.mkdir(parents=True, exist_ok=True)
        save_pattern(args.out, data)
        print(f"pattern: {args.out}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("posture", help="search a pattern's c_h, c_k for a slope by walking episodes (thesis 5.3)")
    p.add_argument("pattern", help="pattern name or YAML path")
    p.add_argument("--slope", type=finite_float, required=True, help="terrain slope, degrees (uphill positive)")
    p.add_argument("--robot", default="nusbip", help="robot name or YAML path (default nusbip)")
    p.add_argument("--c-h", type=grid_triple, default=(-0.3, 0.15, 0.025),
                   help=f"c_h grid FIRST:LAST:STEP (rad); {EQUALS_FORM}")
    p.add_argument("--c-k", type=grid_triple, default=(0.0, 0.4, 0.1), help="c_k grid FIRST:LAST:STEP (rad)")
    p.add_argument("--v0s", default="0.3,0.5,0.8", help="initial speeds every cell must walk from (m/s)")
    p.add_argument("--duration", type=positive_float, default=20.0, help="simulated seconds per episode (default 20)")
    p.add_argument("--target-speed", type=positive_float,
                   help="m/s (default: the pattern's target_speed_m_s, else 0.45)")
    p.add_argument("--step-scale", type=positive_float, metavar="R",
                   help="step-length scale R_I = R_II in every cell (thesis 5.2; default the pattern file's, "
                        "else 1); written into --out")
    p.add_argument("--omega-h", type=positive_float, metavar="W",
                   help="stride frequency omega_h (rad/s) in every cell (thesis 5.1: t1, t2 follow as "
                        "fractions of Ts; default the pattern file's); written into --out")
    p.add_argument("--min-step-length", type=positive_float, metavar="M",
                   help="choose among the cells whose walks step at least M metres (ground truth, ankle to "
                        "ankle), in place of the speed match")
    p.add_argument("--converged", action="store_true",
                   help="a cell walks only when every walk also settles into a limit cycle (the sweeps' test)")
    p.add_argument("--out", type=Path, help="write the pattern with the chosen c_h, c_k here")
    p.add_argument("--name", help="name in the written file (default: its file stem)")
    p.add_argument("--json", type=Path, help="every cell's result as JSON")
    add_runner_options(p, workers=True)
    p.set_defaults(func=_run)

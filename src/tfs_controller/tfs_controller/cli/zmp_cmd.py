"""``tfs zmp``: the planned ZMP of each pattern against that of the limit cycle it walks (thesis 4.4).

Each pattern is walked as ``tfs walk`` walks it (in-process, supervisor on, recorded to
``OUT/bags/<pattern>``); the comparison (tfs_controller.limit_cycle_zmp) reads the bag.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from mujoco_bridge.cli.argtypes import positive_float
from mujoco_bridge.core.robot import load_robot
from tfs_controller.limit_cycle_zmp import PHASE, ZmpComparison, across_patterns, planned_zmp, walked_zmp
from tfs_pattern_gen.core.pattern_file import load_pattern

DEFAULT_PATTERNS = "x_sym,flat_op1,x_asym1,x_cat1,x_cat2"  # the shipped flat patterns that walk 30 s from 0.8 m/s


def plot(comparisons: list[ZmpComparison], r_across: float | None, path: Path, foot: Any) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4), gridspec_kw={"width_ratios": [2, 1]})
    cmap = plt.get_cmap("tab10")
    for i, c in enumerate(comparisons):
        ax.plot(PHASE, c.planned_m, "--", color=cmap(i), lw=1.0)
        ax.plot(PHASE, c.walked_m, "-", color=cmap(i), lw=1.4, label=f"{c.pattern} (r {c.r:.2f})")
        bx.plot(c.planned_m.mean(), c.walked_m.mean(), "o", color=cmap(i))
        bx.annotate(c.pattern, (c.planned_m.mean(), c.walked_m.mean()), fontsize=7, xytext=(3, 3),
                    textcoords="offset points")
    for y in (foot.toe_length_m, -foot.heel_length_m):
        ax.axhline(y, color="k", lw=0.6, ls=":")
    ax.set_xlabel("fraction of the step (touch-down to touch-down)")
    ax.set_ylabel("ZMP from the stance ankle (m)")
    ax.set_title("planned (dashed) and limit-cycle (solid) ZMP; dotted: the sole", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    bx.set_xlabel("planned mean ZMP (m)")
    bx.set_ylabel("limit-cycle mean ZMP (m)")
    bx.set_title("across patterns" + (f": r {r_across:.2f}" if r_across is not None else ""), fontsize=9)
    bx.grid(alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _run(args: argparse.Namespace) -> int:
    from tfs_controller.cli.walk_cmd import walk_once

    robot = load_robot(args.robot)
    out: Path = args.out
    comparisons = []
    for name in [p.strip() for p in args.patterns.split(",") if p.strip()]:
        pf = load_pattern(name)  # an unknown pattern: one-line error, exit 2
        bag = out / "bags" / pf.name
        summary = walk_once(args.robot, "flat", name, args.v0, args.duration, [], 0, bag)
        if summary["fell"]:
            print(f"tfs zmp: {pf.name} fell at {summary['fall_time_s']:.2f} s from v0 {args.v0}: left out",
                  file=sys.stderr)
            continue
        walked, used = walked_zmp(bag, robot)
        c = ZmpComparison(pf.name, planned_zmp(pf.pattern, robot, pf.slope_rad), walked, used,
                          summary["limit_cycle_period_steps"])
        comparisons.append(c)
        d = c.to_dict()
        print(f"{pf.name:10s} r {d['r']:+.3f}  mean planned {d['planned_mean_m']:+.4f} walked "
              f"{d['walked_mean_m']:+.4f} m  range planned {d['planned_range_m']:.4f} walked "
              f"{d['walked_range_m']:.4f} m  (cycle {summary['limit_cycle_period_steps']}, {used} steps)")
    if not comparisons:
        print("tfs zmp: no pattern walked", file=sys.stderr)
        return 1
    r_across = across_patterns(comparisons)
    print("across patterns (walked mean against planned mean): r "
          + (f"{r_across:+.3f}" if r_across is not None else "n/a (fewer than 3 patterns)"))
    png = out / "zmp_correlation.png"
    plot(comparisons, r_across, png, robot.foot)
    result = {"robot": robot.name, "v0_mps": args.v0, "duration_s": args.duration, "r_across_patterns": r_across,
              "patterns": [c.to_dict() for c in comparisons], "plot": str(png)}
    json_path = args.json or out / "zmp_correlation.json"
    json_path.parent.mkdir(parents=True, exist_ok=True)
    json_path.write_text(json.dumps(result, indent=2), encoding="utf-8")
    print(f"plot: {png}\njson: {json_path}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("zmp", help="planned ZMP against the limit cycle's, per pattern and across them (thesis 4.4)")
    p.add_argument("--patterns", default=DEFAULT_PATTERNS, help=f"comma-separated (default {DEFAULT_PATTERNS})")
    p.add_argument("--robot", default="nusbip", help="robot name or YAML path (default nusbip)")
    p.add_argument("--v0", type=positive_float, default=0.8, help="initial speed, m/s (default 0.8)")
    p.add_argument("--duration", type=positive_float, default=30.0, help="simulated seconds per walk (default 30)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="bags, plot and JSON go here")
    p.add_argument("--json", type=Path, default=None, metavar="F", help="default DIR/zmp_correlation.json")
    p.set_defaults(func=_run)

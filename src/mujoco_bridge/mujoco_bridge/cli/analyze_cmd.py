"""``tfs analyze BAG``: plots, summary JSON and a Markdown report from recorded topics only."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from mujoco_bridge.bag.reader import BagError
from mujoco_bridge.core.errors import ConfigError


def time_window(text: str) -> tuple[float, float]:
    """``T0:T1`` in seconds, T0 < T1."""
    try:
        t0, t1 = (float(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected T0:T1 (seconds), got {text!r}") from None
    if not 0.0 <= t0 < t1:
        raise argparse.ArgumentTypeError(f"expected 0 <= T0 < T1, got {text!r}")
    return t0, t1


def _run(args: argparse.Namespace) -> int:
    from mujoco_bridge.analysis.report import analyze, floquet_text, write_json  # matplotlib only when used

    out = Path(args.out) if args.out else Path(args.bag).resolve().parent / f"{Path(args.bag).resolve().name}_analysis"
    try:
        res = analyze(args.bag, out, robot=args.robot, reference_topic=args.reference, window_s=args.window)
    except (BagError, ConfigError) as err:  # one line, no traceback
        print(f"tfs analyze: error: {err}", file=sys.stderr)
        return 2
    s = res.summary
    if args.json:
        write_json(args.json, s)
    print(f"{s['bag']}: {s['sim_time_s']} s, {s['touchdowns']} touch-downs, {s['steps']} steps, "
          f"distance {s['distance_m']} m, fell {s['fell']}"
          + (f" at {s['fall_time_s']} s" if s["fell"] else ""))
    if s["steps"]:
        # The figures tfs walk prints, by its definition (tfs_controller.gait_summary), rounded alike.
        print(f"step_length_m {s.get('step_length_m')}, step_period_s {s.get('step_period_s')}, "
              f"mean_speed_mps {s.get('mean_speed_mps')}; touch-down speed fixed point "
              f"{s['fixed_point_speed_mps']} m/s; largest Floquet multiplier {floquet_text(s)}")
    for note in res.notes:
        print(f"note: {note}")
    print(f"report: {res.report}  ({len(res.plots)} plots; load {res.timings_s['load']:.2f} s, "
          f"events {res.timings_s['events']:.2f} s, plots {res.timings_s.get('plots', 0.0):.2f} s)")
    return 0


def register(subparsers: Any) -> None:
    """Add ``analyze`` to the ``tfs`` parser."""
    p = subparsers.add_parser("analyze", help="plots, summary and report of a recorded run (bag only)")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--out", help="output directory (default: <bag>_analysis next to the bag)")
    p.add_argument("--json", help="write the summary JSON here")
    p.add_argument("--robot", help="robot name or YAML the run used (default: nusbip for a planar bag; for a 3D "
                   "bag the robot its /robot_description names, else hoap1)")
    p.add_argument("--window", type=time_window, metavar="T0:T1",
                   help="stick diagram and joint plot (and a 3D run's frontal plots) over this run time span, s "
                        "(default: the stick diagram over the whole run, the joints over the last 4 steps)")
    p.add_argument("--reference", help="reference JointState topic (default: one named *reference*/*pattern*)")
    p.set_defaults(func=_run)

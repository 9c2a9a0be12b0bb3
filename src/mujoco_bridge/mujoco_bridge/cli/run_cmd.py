"""``tfs run``: the main job. For now: the standing graph, recorded, summarised from its bag."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from mujoco_bridge.bag.reader import BagError
from mujoco_bridge.cli.launch_cmd import add_run_options, launch_scenario, resolve_scenario
from mujoco_bridge.core.figures import rounded
from mujoco_bridge.run_summary import format_summary, summarize


def _run(args: argparse.Namespace) -> int:
    sc = resolve_scenario(args)
    result, bag = launch_scenario(sc, args.bag, args.timeout, composed=args.compose,
                                  recorder_process=args.recorder_process)
    if result.exit_code != 0:
        print(f"tfs run: the graph failed (exit {result.exit_code}); bag so far: {bag}", file=sys.stderr)
        return result.exit_code
    try:
        summary = summarize(bag, sc.duration_s)
    except BagError as err:
        print(f"tfs run: {err}", file=sys.stderr)
        return 1
    summary["wall_time_s"] = result.wall_time_s
    print(format_summary(summary))
    if sc.v0_mps is not None:  # a walking scenario: the gait, from the same bag
        from mujoco_bridge.core.robot import load_robot
        from tfs_controller.cli.walk_cmd import print_gait
        from tfs_controller.gait_summary import summarize_bag

        gait = summarize_bag(bag, mass_kg=load_robot(sc.robot).total_mass_kg(), duration_s=sc.duration_s)
        gait = rounded(gait)
        print_gait(gait)
        summary["gait"] = gait
    if args.json:
        args.json.write_text(json.dumps(summary, indent=2))
    print(f"bag: {bag}")
    return 0 if summary["complete"] else 1


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="the main job: run the graph, record it, print a summary")
    add_run_options(p, default_scenario="walk", no_record=False)  # the summary is read from the bag
    p.add_argument("--json", type=Path, help="also write the summary as JSON")
    p.set_defaults(func=_run)

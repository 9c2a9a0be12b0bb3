"""``tfs walk``: one walking episode, recorded to a bag, summarised from that bag."""

from __future__ import annotations

import argparse
import json
import sys
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from mujoco_bridge.core.pushes import parse_push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import FALL_HIP_HEIGHT_FRACTION, run_episode
from tfs_controller.gait_summary import summarize_bag
from tfs_pattern_gen.core.pattern_file import load_pattern

SUMMARY_KEYS = (
    "fell", "fall_time_s", "steps", "sim_time_s", "distance_m", "mean_speed_mps", "step_length_m",
    "step_period_s", "limit_cycle_period_steps", "trunk_pitch_max_abs_rad", "velocity_min_phase",
    "cost_of_transport",
)


def add_walk_options(p: argparse.ArgumentParser) -> None:
    """Options shared by ``tfs walk`` and ``tfs sweep``."""
    p.add_argument("--robot", default="nusbip", help="robot name or YAML path (default nusbip)")
    p.add_argument("--terrain", default="flat", help='"flat", "slope:DEG" or "profile:..." (default flat)')
    p.add_argument("--pattern", default="x_sym", help="pattern name or YAML path (default x_sym)")
    p.add_argument("--duration", type=float, default=30.0, help="simulated seconds (default 30)")
    p.add_argument("--push", action="append", default=[], metavar="T0:T1:FX", help="push on the trunk (N)")
    p.add_argument("--mode", choices=("inproc", "graph"), default="inproc")
    p.add_argument("--seed", type=int, default=0)


def default_bag_dir(kind: str = "walk") -> Path:
    return Path("bags") / f"{datetime.now(UTC).strftime('%Y%m%dT%H%M%SZ')}_{kind}"


def walk_graph(robot_name: str, terrain_spec: str, pattern_name: str, v0: float, duration: float,
               push_specs: list[str], bag: Path, timeout_s: float | None = None) -> str | None:
    """The same episode as separate ROS 2 nodes in lockstep (ros2_ws/launch/walk.launch.yaml).

    Returns None, or why the graph failed. A fall does not stop a graph run: the
    summary, computed from the bag, finds it.
    """
    from mujoco_bridge.cli.launch_cmd import launch_scenario
    from mujoco_bridge.core.scenario import Scenario, workspace_dir

    sc = Scenario(name="walk", source=Path("tfs walk"), launch_file=workspace_dir() / "launch" / "walk.launch.yaml",
                  robot=robot_name, terrain=terrain_spec, duration_s=duration,
                  pushes=tuple(parse_push(s) for s in push_specs), pattern=pattern_name, v0_mps=v0)
    result, _ = launch_scenario(sc, bag, timeout_s)
    return None if result.exit_code == 0 else f"graph exit code {result.exit_code}"


def walk_once(robot_name: str, terrain_spec: str, pattern_name: str, v0: float, duration: float,
              push_specs: list[str], seed: int, bag: Path, mode: str = "inproc") -> dict[str, Any]:
    """Run one episode into ``bag`` and return the summary computed from the bag."""
    robot = load_robot(robot_name)
    terrain = parse_terrain(terrain_spec)
    pf = load_pattern(pattern_name)
    pushes = [parse_push(s) for s in push_specs]
    if mode == "graph":
        failure = walk_graph(robot_name, terrain_spec, pattern_name, v0, duration, push_specs, bag)
        if failure is not None:
            raise RuntimeError(failure)
        fall_reason = None
    else:
        result = run_episode(robot, terrain, pf.pattern, v0, duration, pushes, seed, bag, slope_rad=pf.slope_rad)
        fall_reason = result.fall_reason
    stand = robot.foot.height_m + robot.thigh.length_m + robot.shank.length_m
    flat = terrain.vertices() and len(terrain.vertices()) == 1 and terrain.slope_at(0.0) == 0.0
    summary = summarize_bag(bag, mass_kg=robot.total_mass_kg(), duration_s=duration,
                            fall_height_m=FALL_HIP_HEIGHT_FRACTION * stand if flat else None)
    summary.update(v0_mps=v0, robot=robot.name, terrain=terrain.spec, pattern=pf.name,
                   fall_reason=fall_reason, seed=seed, mode=mode)
    return summary


def print_gait(summary: dict[str, Any]) -> None:
    for key in SUMMARY_KEYS:
        value = summary[key]
        print(f"{key:26s} {value:.4g}" if isinstance(value, float) else f"{key:26s} {value}")
    print(f"{'touchdown_speeds_mps':26s} {[round(v, 3) for v in summary['touchdown_speeds_mps'][-10:]]} (last 10)")


def _walk(args: argparse.Namespace) -> int:
    bag = args.bag or default_bag_dir()
    try:
        summary = walk_once(args.robot, args.terrain, args.pattern, args.v0, args.duration, args.push, args.seed,
                            bag, args.mode)
    except RuntimeError as err:
        print(f"tfs walk: {err}; bag so far: {bag}", file=sys.stderr)
        return 1
    print_gait(summary)
    print(f"bag: {bag}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(summary, indent=2))
    return 1 if summary["fell"] else 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("walk", help="one walking episode (in-process or as a ROS 2 graph), recorded and summarised")
    add_walk_options(p)
    p.add_argument("--v0", type=float, default=0.8, help="initial forward trunk speed, m/s (default 0.8)")
    p.add_argument("--bag", type=Path, help="bag directory (default bags/<UTC time>_walk)")
    p.add_argument("--json", type=Path, help="also write the summary as JSON")
    p.set_defaults(func=_walk)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(prog="tfs")
    register(parser.add_subparsers(dest="command", required=True))
    ns = parser.parse_args()
    sys.exit(ns.func(ns))

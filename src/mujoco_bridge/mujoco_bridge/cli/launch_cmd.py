"""``tfs launch [SCENARIO] [--duration S]``: the graph as separate processes."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path

from mujoco_bridge.bag.destination import check_bag_destination
from mujoco_bridge.cli.argtypes import positive_float
from mujoco_bridge.core.launch_description import NodeLaunch, compose, load_launch
from mujoco_bridge.core.pushes import parse_push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.scenario import Scenario, load_scenario
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.launcher import Launcher, LaunchResult


def add_run_options(p: argparse.ArgumentParser, default_scenario: str = "walk", no_record: bool = True) -> None:
    """The options ``tfs launch`` and ``tfs run`` share; ``no_record``: offer --no-record (not for
    ``tfs run``, whose summary is read from the bag)."""
    p.add_argument("scenario", nargs="?", default=default_scenario,
                   help=f"scenario name in ros2_ws/scenarios, or a YAML path (default {default_scenario})")
    p.add_argument("--duration", type=positive_float, help="simulated seconds (overrides the scenario)")
    p.add_argument("--robot", help="robot name or YAML path (overrides the scenario)")
    p.add_argument("--terrain", help="flat | slope:DEG | profile:DEG@X,... (overrides the scenario)")
    p.add_argument("--push", action="append", default=[], metavar="T0:T1:FX", help="extra push, sim time")
    p.add_argument("--bag", type=Path, help="bag directory (default bags/<UTC time>_<scenario>)")
    p.add_argument("--timeout", type=positive_float, help="give up after this much wall time (s)")
    if no_record:
        p.add_argument("--no-record", action="store_true", help="leave the recorder out (nothing is recorded)")
    p.add_argument("--no-supervisor", action="store_true", help="leave the high-level supervisor out")
    p.add_argument("--compose", action="store_true",
                   help="bridge and controller as two nodes in one process, the tick handed over by a call")
    p.add_argument("--recorder-process", action="store_true",
                   help="the recorder as a process of its own (default: in the bridge's process, which "
                        "hands it the per-tick topics by call)")


def resolve_scenario(args: argparse.Namespace) -> Scenario:
    sc = load_scenario(args.scenario)
    changes: dict[str, object] = {}
    if args.duration is not None:
        changes["duration_s"] = args.duration
    if args.robot:
        changes["robot"] = args.robot
    if args.terrain:
        changes["terrain"] = args.terrain
    if args.push:
        changes["pushes"] = sc.pushes + tuple(parse_push(t) for t in args.push)
    sc = dataclasses.replace(sc, **changes) if changes else sc  # type: ignore[arg-type]
    # Fail here, in one line, rather than in a node process after the graph started.
    load_robot(sc.robot)
    parse_terrain(sc.terrain)
    return sc


def default_bag_dir(scenario: str) -> Path:
    return Path("bags") / f"{datetime.now(UTC).strftime('%Y%m%dT%H%M%SZ')}_{scenario}"


def launch_scenario(sc: Scenario, bag: Path | None, timeout_s: float | None = None,
                    record: bool = True, extra_args: dict[str, str] | None = None,
                    supervisor: bool = True,
                    monitor: Callable[[Launcher], None] | None = None,
                    composed: bool = False,
                    extra_nodes: tuple[NodeLaunch, ...] = (),
                    recorder_process: bool = False) -> tuple[LaunchResult, Path]:
    """Run the scenario's graph; ``extra_args`` fill launch arguments the scenario cannot
    (a walking start state, computed from the pattern by tfs_controller); ``extra_nodes`` join
    it before the bridge (a learner: tfs walk --agent). ``composed``: the controller in the
    bridge's process. The recorder runs in the bridge's process too (the bag written where the
    bytes are made, tfs_controller.composed_node), or as a process of its own with
    ``recorder_process``."""
    bag_dir = (bag or default_bag_dir(sc.name)).resolve()
    if record:
        check_bag_destination(bag_dir, sc.duration_s or None)  # a clear error now, not in the recorder later
    if extra_args is None and sc.v0_mps is not None:
        from tfs_controller.graph_start import start_args  # walking scenarios: the controller package knows

        extra_args = start_args(sc)
    args = {**sc.launch_args(), "bag_dir": str(bag_dir), **(extra_args or {})}
    if not record:
        args["start_wait_s"] = "0.0"  # no recorder to wait for
    nodes = load_launch(sc.launch_file, args)
    if not record:
        nodes = [n for n in nodes if n.executable != "recorder"]
    if not supervisor or not getattr(sc, "supervisor", True):
        nodes = [n for n in nodes if n.executable != "tfs_supervisor"]
        # no supervisor's decision to hold a tick for
        nodes = [dataclasses.replace(n, params={**n.params, "supervisor_wait_s": "0.0"})
                 if "supervisor_wait_s" in n.params else n for n in nodes]
    together = ("mujoco_bridge", *(("tfs_controller",) if composed else ()),
                *(("recorder",) if record and not recorder_process else ()))
    if len(together) > 1:  # one process (tfs_controller.composed_node)
        nodes = compose(nodes, together)
    if sc.parameter_changes:  # played on sim time by a node of their own, through the parameter services
        from mujoco_bridge.scenario_player_node import changes_yaml

        nodes.insert(-1, NodeLaunch("mujoco_bridge", "scenario_player", "scenario_player",
                                    params={"changes_yaml": changes_yaml(sc.parameter_changes)}))
    for extra in extra_nodes:
        nodes.insert(-1, extra)
    shared = f" ({' + '.join(together)} in one)" if len(together) > 1 else ""
    print(f"[launch] {sc.name}: {len(nodes)} processes{shared}, {sc.duration_s:g} s on {sc.terrain}, robot {sc.robot}")
    result = Launcher(nodes, monitor=monitor).run(timeout_s=timeout_s)
    if record and not (bag_dir / "metadata.yaml").exists() and any(bag_dir.glob("*.mcap")):
        recover_cut_off_bag(bag_dir)
    return result, bag_dir


def recover_cut_off_bag(bag_dir: Path) -> None:
    """The recorder's process ended without closing the bag (killed; in the bridge's process, a
    killed bridge): keep what it had flushed (``tfs bag recover``), and say so."""
    from mujoco_bridge.bag import BagError, recover_bag

    try:
        res = recover_bag(bag_dir)
    except BagError as err:
        print(f"[launch] the recording was cut off and cannot be recovered: {err}")
        return
    print(f"[launch] the recording was cut off (its process did not close the bag): recovered "
          f"{res.message_count} messages, {(res.end_ns - res.start_ns) / 1e9:.3f} s of sim time")


def _run(args: argparse.Namespace) -> int:
    sc = resolve_scenario(args)
    try:
        result, bag = launch_scenario(sc, args.bag, args.timeout, record=not args.no_record,
                                      supervisor=not args.no_supervisor, composed=args.compose,
                                      recorder_process=args.recorder_process)
    except ValueError as err:  # --compose on a graph without a bridge and a controller
        print(f"tfs launch: {err}", file=sys.stderr)
        return 2
    where = "nothing recorded" if args.no_record else f"bag {bag}"
    print(f"[launch] exit {result.exit_code} after {result.wall_time_s:.1f} s wall; {where}")
    return result.exit_code


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("launch", help="start a graph of nodes from a scenario")
    add_run_options(p)
    p.set_defaults(func=_run)

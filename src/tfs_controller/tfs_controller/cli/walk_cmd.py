"""``tfs walk [SCENARIO.yaml]``: one walking episode, recorded to a bag, summarised from that bag.

A scenario file (ros2_ws/scenarios/, mujoco_bridge.core.scenario) gives the
robot, terrain, pattern, v0, duration, pushes and time-tagged parameter
changes; options given on the command line override its robot/terrain/...
The gait-event supervisor (thesis ch. 5, core.supervisor) runs unless
``--no-supervisor`` or the scenario's ``supervisor: false``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from mujoco_bridge.bag.destination import check_bag_destination
from mujoco_bridge.bag.reader import BagError
from mujoco_bridge.cli.argtypes import finite_float, positive_float
from mujoco_bridge.core.episode_end import FALL_HIP_HEIGHT_FRACTION
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.figures import rounded
from mujoco_bridge.core.mjcf import standing_hip_height
from mujoco_bridge.core.pushes import parse_push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.scenario import ParameterChange, Scenario, load_scenario
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.supervisor import SUPERVISOR_PARAMS
from tfs_controller.core.walking3d import check_heading_gain
from tfs_controller.episode import PATTERN_NODE, make_supervisor, run_episode
from tfs_controller.gait_summary import GaitLog, summarize_arrays, summarize_bag
from tfs_controller.initial_state_3d import LateralStart, natural_roll_rate_rad_s
from tfs_pattern_gen.core.pattern_file import load_pattern
from tfs_pattern_gen.pattern_gen_params import ONLINE_PARAMS

SUMMARY_KEYS = (
    "fell", "fall_time_s", "steps", "sim_time_s", "distance_m", "mean_speed_mps", "step_length_m",
    "step_period_s", "limit_cycle_period_steps", "trunk_pitch_max_abs_rad", "velocity_min_phase",
    "cost_of_transport",
)


def add_walk_options(p: argparse.ArgumentParser, defaults: bool = True, graph_mode: bool = True) -> None:
    """Options shared by ``tfs walk`` and ``tfs sweep`` (walk: None = the scenario's or the default);
    ``graph_mode``: offer ``--mode inproc|graph`` (sweeps run in process only)."""
    d = (lambda v: v) if defaults else (lambda v: None)
    p.add_argument("--robot", default=d("nusbip"), help="robot name or YAML path (default nusbip)")
    p.add_argument("--terrain", default=d("flat"), help='"flat", "slope:DEG" or "profile:..." (default flat)')
    p.add_argument("--pattern", default=d("x_sym"), help="pattern name or YAML path (default x_sym)")
    p.add_argument("--duration", type=positive_float, default=d(30.0), help="simulated seconds (default 30)")
    p.add_argument("--push", action="append", default=[], metavar="T0:T1:FX", help="push on the trunk (N)")
    if graph_mode:
        p.add_argument("--mode", choices=("inproc", "graph"), default="inproc",
                       help="inproc: one process (default); graph: the ROS 2 nodes in lockstep")
    p.add_argument("--seed", type=int, default=0)


# Below the bridge's 0.1-s lockstep deadline; a decision takes a few ms (agent, pattern generator).
DECISION_WAIT_S = 0.08


def default_bag_dir(kind: str = "walk") -> Path:
    return Path("bags") / f"{datetime.now(UTC).strftime('%Y%m%dT%H%M%SZ')}_{kind}"


def walk_graph(robot_name: str, terrain_spec: str, pattern_name: str, v0: float, duration: float,
               push_specs: list[str], bag: Path, timeout_s: float | None = None,
               supervisor: bool = True, changes: tuple[ParameterChange, ...] = (),
               lateral: LateralStart | None = None, composed: bool = False,
               extra_nodes: tuple[Any, ...] = (), heading_gain: float = 0.0,
               recorder_process: bool = False, push_stiffness: bool = False,
               push_posture: str = "") -> tuple[str | None, float | None]:
    """The same episode as separate ROS 2 nodes in lockstep (ros2_ws/launch/walk.launch.yaml).

    Returns (None, or why the graph failed: the bridge's own error line when it has one, a
    diverged simulation; the sim time the bridge ran to when it ended its run itself, not at a
    fall: None otherwise). A fall ends the run at the tick an in-process episode would end
    (the bridge's ``stop_on_fall``); the summary, computed from the bag, finds it.
    """
    from mujoco_bridge.cli.launch_cmd import launch_scenario
    from mujoco_bridge.core.scenario import Scenario, workspace_dir

    sc = Scenario(name="walk", source=Path("tfs walk"), launch_file=workspace_dir() / "launch" / "walk.launch.yaml",
                  robot=robot_name, terrain=terrain_spec, duration_s=duration,
                  pushes=tuple(parse_push(s) for s in push_specs), pattern=pattern_name, v0_mps=v0,
                  parameter_changes=changes,
                  lateral=None if lateral is None else (lateral.hip_roll_rad, lateral.hip_roll_rate_rad_s))
    from tfs_controller.graph_start import start_args

    launch_args = start_args(sc)
    launch_args["heading_gain"] = repr(float(heading_gain))
    if push_stiffness:  # the reflex runs on the controller's push-force observer (its stride sensing)
        launch_args["stride_sensing"] = launch_args["push_stiffness"] = "true"
    if push_posture:  # so does the push posture, from this basic pattern's slope regressions
        launch_args["stride_sensing"], launch_args["push_posture"] = "true", push_posture
    if extra_nodes:  # a learner deciding at touch-downs: the controller holds the next tick for its pattern,
        launch_args["decision_wait_s"] = str(DECISION_WAIT_S)  # and tick 0 waits for it to be connected
        topics = [agent_action_topic(n.name) for n in extra_nodes]  # advertised once it reaches /tfs_pattern_gen
        # beside the launch file's default, the pattern generator's topic
        launch_args["wait_for_topics"] = ",".join(["/tfs_pattern", *topics])
        if any(n.name == "tfs_stride_agent" for n in extra_nodes):
            launch_args["stride_sensing"] = "true"  # the controller puts the agent's state on /gait_events
    result, _ = launch_scenario(sc, bag, timeout_s, extra_args=launch_args, supervisor=supervisor, composed=composed,
                                extra_nodes=extra_nodes, recorder_process=recorder_process)
    ran_s = bridge_ran_s(result.lines.get("mujoco_bridge", []))
    if result.exit_code == 0:
        return None, ran_s
    said = [ln.rsplit("]: ", 1)[-1].removesuffix("; stopping") for ln in result.lines.get("mujoco_bridge", [])
            if "simulation diverged" in ln]
    if said:
        return said[-1], ran_s
    if timeout_s is not None and result.wall_time_s >= timeout_s:
        return f"graph timed out after {timeout_s:g} s wall time", ran_s
    dead = [f"{n} (exit {c})" for n, c in result.returncodes.items() if c not in (0, -2, None)]
    return f"graph exit code {result.exit_code}" + (f": {', '.join(dead)}" if dead else ""), ran_s


def bridge_ran_s(lines: list[str]) -> float | None:
    """The sim time of the bridge's last line ``done: 12.000 s simulated, ...`` when it ended the
    run itself and not at a fall (``stop_on_fall``); None otherwise (a fall, a killed bridge).

    This, not the bag's last tick, is how long the run was: a recorder can lose the run's tail
    (Fast DDS's shared-memory transport has been seen not to deliver to a subscriber again after
    it was stopped, tests/test_faults.py), and those ticks are losses, not a fall."""
    if any("the run ends, as an in-process episode does" in ln for ln in lines):
        return None
    done = [ln.rsplit("done: ", 1)[1] for ln in lines if "done: " in ln and " s simulated" in ln]
    try:
        return float(done[-1].split(" s simulated", 1)[0]) if done else None
    except ValueError:
        return None


def balance_agent_launch(robot: str, pattern: str, policy: Path, stages: Any = (),
                         policy_dir: Path | None = None) -> Any:
    """/tfs_balance_agent in a walking graph, learning off (tfs_learning.balance_agent_node), with a
    variable-speed scenario's stages and their policy directory."""
    from mujoco_bridge.core.launch_description import NodeLaunch
    from tfs_learning.balance_runner import stages_text

    return NodeLaunch("tfs_learning", "tfs_balance_agent", "tfs_balance_agent",
                      params={"robot": robot, "pattern": pattern, "policy": str(policy), "use_sim_time": "true",
                              "speed_stages": stages_text(stages),
                              "stage_policy_dir": "" if policy_dir is None else str(policy_dir.resolve())})


def stride_agent_launch(robot: str, pattern: str, policy: Path) -> Any:
    """/tfs_stride_agent in a walking graph, learning off (tfs_learning.stride_agent_node)."""
    from mujoco_bridge.core.launch_description import NodeLaunch

    return NodeLaunch("tfs_learning", "tfs_stride_agent", "tfs_stride_agent",
                      params={"robot": robot, "pattern": pattern, "policy": str(policy), "use_sim_time": "true"})


def agent_action_topic(node_name: str) -> str:
    """The topic a learner node publishes each decision on (and advertises once connected)."""
    if node_name == "tfs_stride_agent":
        from tfs_learning.stride_agent_node import ACTION_TOPIC as STRIDE_TOPIC

        return STRIDE_TOPIC
    from tfs_learning.balance_agent_node import ACTION_TOPIC

    return ACTION_TOPIC


def graph_agent_actions(bag: Path | None, node_name: str = "tfs_balance_agent") -> list[float]:
    """A learner's decisions a graph run's bag holds (``agent_action_topic``)."""
    from mujoco_bridge.bag.reader import open_messages

    if bag is None:
        return []
    topic = agent_action_topic(node_name)
    return [float(m.data) for *_, m in open_messages(bag, [topic])]  # type: ignore[attr-defined]


def check_changes(changes: tuple[ParameterChange, ...], source: str) -> None:
    """Names and ranges: /tfs_pattern_gen's online parameters, /tfs_supervisor's SUPERVISOR_PARAMS."""
    online = {p.name: p for p in ONLINE_PARAMS}
    for i, c in enumerate(changes):
        where = f"parameter_changes[{i}]"
        if c.node == PATTERN_NODE:
            if c.name not in online:
                raise ConfigError(source, f"{where}.name", f"not a /tfs_pattern_gen online parameter "
                                  f"(known: {', '.join(online)})")
            why = online[c.name].check(c.value)
            if why:
                raise ConfigError(source, f"{where}.value", why)
        elif c.name not in SUPERVISOR_PARAMS:
            raise ConfigError(source, f"{where}.name", f"not a /tfs_supervisor parameter "
                              f"(known: {', '.join(SUPERVISOR_PARAMS)})")


def walk_once(robot_name: str, terrain_spec: str, pattern_name: str, v0: float, duration: float,
              push_specs: list[str], seed: int, bag: Path | None, mode: str = "inproc",
              changes: tuple[ParameterChange, ...] = (), supervisor: bool = True,
              pushes_extra: tuple[Any, ...] = (), timeout_s: float | None = None,
              lateral: LateralStart | None = None, composed: bool = False,
              agent_hook: Any = None, agent_node: Any = None, heading_gain: float = 0.0,
              recorder_process: bool = False, push_stiffness: bool = False,
              push_posture: str = "") -> dict[str, Any]:
    """Run one episode into ``bag`` and return the summary computed from the bag.

    ``lateral`` None: the pattern file's lateral start when it names one (3D).
    ``agent_hook``: a learner's per-tick hook (in process only), e.g. the balance agent's;
    ``agent_node``: its node (a NodeLaunch) in a graph run. ``heading_gain``: the 3D controller's
    heading hold (``WalkingController3D``; 0: eq 6.7). ``push_stiffness``: in the graph, the
    controller's push stiffness reflex, ``push_posture`` (a basic pattern's name, "" off) its push
    posture (in process the caller puts both in ``agent_hook``).

    ``bag`` None (in-process only): nothing is written; the summary comes from the same per-tick
    values taken live (gait_summary.GaitLog), with ``bag`` None and no ``message_counts``."""
    if bag is None and mode != "inproc":
        raise ValueError("a graph run is always recorded: give it a bag directory")
    robot = load_robot(robot_name)
    terrain = parse_terrain(terrain_spec)
    pf = load_pattern(pattern_name)
    pf.check_robot(robot.name, robot.is_3d)  # ValueError: a 3D pattern on a planar robot, or the reverse
    if heading_gain and not robot.is_3d:  # before any process starts
        raise ValueError(f"--heading-gain {heading_gain:g}: robot {robot.name} is planar (no hip yaw joints)")
    if lateral is None and robot.is_3d:
        lateral = LateralStart.from_pattern_meta(pf.meta)  # None: the robot's natural start (episode.start_state)
    pushes = [*pushes_extra, *(parse_push(s) for s in push_specs)]
    extra: dict[str, Any] = {}
    log = GaitLog(CONTACT_THRESHOLD_N) if bag is None else None  # no bag: summarised live
    if mode == "graph":
        assert bag is not None  # refused above
        failure, ran_s = walk_graph(robot_name, terrain_spec, pattern_name, v0, duration,
                             [*push_specs, *(f"{p.start_s}:{p.end_s}:{p.force_n}" for p in pushes_extra)], bag,
                             timeout_s, supervisor=supervisor, changes=tuple(changes), lateral=lateral,
                             composed=composed, extra_nodes=() if agent_node is None else (agent_node,),
                             heading_gain=heading_gain, recorder_process=recorder_process,
                             push_stiffness=push_stiffness, push_posture=push_posture)
        fall_reason = None
        try:  # a failed graph run (a node died) is still summarised up to where its bag ends
            extra = {"failure": failure, "recording": recording_losses(bag, ran_s), "run_sim_time_s": ran_s}
        except BagError as err:
            raise RuntimeError(failure or str(err)) from err
    else:
        if bag is not None:
            check_bag_destination(bag, duration)
        sup = make_supervisor(robot, pf.pattern, pf.slope_rad, pf.name) if supervisor else None
        hooks = [h for h in (None if log is None else log.on_tick, agent_hook) if h is not None]

        def tick_hook(sim: Any, sensed: Any, ctrl: Any) -> None:
            for h in hooks:
                h(sim, sensed, ctrl)

        result = run_episode(robot, terrain, pf.pattern, v0, duration, pushes, seed, bag, slope_rad=pf.slope_rad,
                             parameter_changes=changes, supervisor=sup, tick_hook=tick_hook if hooks else None,
                             frontal=pf.frontal, lateral=lateral, heading_gain=heading_gain)
        fall_reason = result.fall_reason
        extra = {"failure": result.diverged,"touchdown_step_lengths_m": result.touchdown_step_lengths_m,
                 "touchdown_times_s": result.touchdown_times_s,
                 "touchdown_slopes_deg": [math.degrees(a) for a in result.touchdown_slopes_rad],
                 "applied_changes": result.applied_changes,
                 "sensed_step_lengths_m": [] if sup is None else sup.state.step_lengths_m,
                 "method2_steps": [] if sup is None else [
                     result.touchdown_step_lengths_m[i] for i in sup.state.method2_steps
                     if i < len(result.touchdown_step_lengths_m)]}
    stand = standing_hip_height(robot)
    flat = terrain.vertices() and len(terrain.vertices()) == 1 and terrain.slope_at(0.0) == 0.0
    fall_height = FALL_HIP_HEIGHT_FRACTION * stand if flat else None
    if bag is None:
        assert log is not None  # made above for a run without a bag
        summary = summarize_arrays(log.arrays(), mass_kg=robot.total_mass_kg(), duration_s=duration,
                                   fall_height_m=fall_height)
        summary.update(bag=None, message_counts={})
    else:
        try:
            # A graph whose bridge ran to its end without a fall did not fall where its bag ends.
            ran_to_end = extra.get("run_sim_time_s") is not None
            summary = summarize_bag(bag, mass_kg=robot.total_mass_kg(), duration_s=None if ran_to_end else duration,
                                    fall_height_m=fall_height)
        except BagError as err:
            if extra.get("failure"):
                raise RuntimeError(extra["failure"]) from err
            raise
    summary.update(v0_mps=v0, robot=robot.name, terrain=terrain.spec, pattern=pf.name,
                   fall_reason=fall_reason, seed=seed, mode=mode, supervisor=supervisor, **extra)
    return summary


def recording_losses(bag: Path, ran_s: float | None = None) -> dict[str, int]:
    """Per-tick messages missing from a graph run's bag, by topic, against the ``ran_s`` the bridge
    ran (None: up to the bag's last tick, a run that ended at a fall or a fault); a stalled
    recorder loses them: reliable, keep-last queues, or the run's tail when it is not delivered to
    again."""
    from mujoco_bridge.run_summary import summarize as summarize_recording

    topics = summarize_recording(bag, ran_s)["topics"]
    return {name: t["expected"] - t["count"] for name, t in sorted(topics.items())
            if t["expected"] is not None and t["count"] < t["expected"] - 1}  # the last tick's reply may miss


def print_gait(summary: dict[str, Any]) -> None:
    """The summary figures, rounded as the JSON and ``tfs analyze`` round them (core.figures)."""
    for key in SUMMARY_KEYS:
        print(f"{key:26s} {rounded(summary[key])}")
        if key == "trunk_pitch_max_abs_rad" and "trunk_roll_max_abs_rad" in summary:  # a 3D robot
            print(f"{'trunk_roll_max_abs_rad':26s} {rounded(summary['trunk_roll_max_abs_rad'])}")
    print(f"{'touchdown_speeds_mps':26s} {rounded(summary['touchdown_speeds_mps'][-10:], 3)} (last 10)")
    if "touchdown_lateral_speeds_mps" in summary:  # a 3D robot: is the lateral motion periodic?
        spread = summary["touchdown_lateral_speed_spread"]
        print(f"{'touchdown_lateral_speeds':26s} {rounded(summary['touchdown_lateral_speeds_mps'][-6:], 3)} (last 6); "
              f"spread over the last 50: {'n/a (fewer steps)' if spread is None else f'{100 * spread:.1f} %'}")


def start_from(hip_roll: float | None, roll_rate: float | None, scenario: tuple[float, float] | None,
               robot_name: str, pattern_name: str) -> LateralStart:
    """The lateral start from the options, else the scenario's, else the pattern file's, else hip
    roll 0 and the robot's natural rate."""
    base = scenario
    if base is None:
        robot, pf = load_robot(robot_name), load_pattern(pattern_name)
        named = LateralStart.from_pattern_meta(pf.meta)
        base = ((named.hip_roll_rad, named.hip_roll_rate_rad_s) if named is not None
                else (0.0, natural_roll_rate_rad_s(robot, 0.5 * pf.pattern.cycle_period_s)))
    return LateralStart(base[0] if hip_roll is None else hip_roll, base[1] if roll_rate is None else roll_rate)


def _walk(args: argparse.Namespace) -> int:
    bag = args.bag or default_bag_dir()
    sc: Scenario | None = load_scenario(args.scenario) if args.scenario else None
    if sc is not None:
        check_changes(sc.parameter_changes, str(sc.source))

    def pick(cli: Any, scenario: Any, default: Any) -> Any:
        return cli if cli is not None else scenario if scenario is not None else default

    robot = pick(args.robot, sc and sc.robot, "nusbip")
    terrain = pick(args.terrain, sc and sc.terrain, "flat")
    pattern = pick(args.pattern, sc and sc.pattern, "x_sym")
    v0 = pick(args.v0, sc and sc.v0_mps, 0.8)
    duration = pick(args.duration, sc and sc.duration_s, 30.0)
    supervisor = not args.no_supervisor and (sc is None or sc.supervisor)
    scenario_start = sc.lateral if sc is not None else None
    lateral = None  # walk_once: the pattern file's start, else the robot's natural roll rate
    if args.start_hip_roll is not None or args.start_roll_rate is not None or scenario_start is not None:
        try:
            lateral = start_from(args.start_hip_roll, args.start_roll_rate, scenario_start, robot, pattern)
        except ValueError as err:
            if isinstance(err, ConfigError):
                raise
            print(f"tfs walk: {err}", file=sys.stderr)
            return 2
    heading_gain = pick(args.heading_gain, sc and sc.heading_gain, 0.0)
    agent_hook: Any = None  # a learner's in-process hook (balance_runner, stride_runner)
    agent_node: Any = None  # or its node in a graph run
    agent = "none" if args.no_agent else args.agent or (sc.agent if sc is not None else "none")
    for flag, on in (("--push-stiffness", args.push_stiffness), ("--push-posture", args.push_posture)):
        if on and (load_robot(robot).is_3d or agent == "balance"):
            print(f"tfs walk: {flag}: the push-force observer is planar (robot {robot}"
                  f"{', agent balance' if agent == 'balance' else ''})", file=sys.stderr)
            return 2
    stiffness: Any = None  # the reflex of an in-process walk (the graph's controller runs its own)
    if args.push_stiffness and args.mode != "graph":
        from tfs_controller.core.push_stiffness import PushStiffness

        stiffness = PushStiffness()
    posture: Any = None
    if args.push_posture:
        from tfs_controller.core.push_posture import push_posture_for

        try:
            posture = push_posture_for(load_robot(robot), pattern)  # refused here, before any process starts
        except ValueError as err:
            print(f"tfs walk: --push-posture: {err}", file=sys.stderr)
            return 2
        if args.mode == "graph":
            posture = None  # the graph's controller runs its own
    if agent == "stride":
        from tfs_learning.stride_runner import StrideAgentHook, load_stride_policy

        try:  # refused here, in one line, before any process starts
            stride_agent, policy_path = load_stride_policy(args.policy, load_robot(robot), pattern)
        except ValueError as err:
            print(f"tfs walk: {err}", file=sys.stderr)
            return 2
        if args.mode == "graph":
            agent_node = stride_agent_launch(robot, pattern, policy_path.resolve())
        else:
            agent_hook = StrideAgentHook(stride_agent, load_robot(robot), posture=posture, stiffness=stiffness)
            agent_hook.policy = str(policy_path)
    elif stiffness is not None or posture is not None:
        from tfs_learning.stride_runner import StrideAgentHook

        agent_hook = StrideAgentHook(None, load_robot(robot), posture=posture, stiffness=stiffness)
    stages = sc.speed_stages if sc is not None else ()
    if stages and args.mode == "graph" and agent != "balance":
        print("tfs walk: a variable-speed scenario (speed_stages) without its agent walks in process only: in the "
              "graph /tfs_balance_agent switches the basic patterns", file=sys.stderr)
        return 2
    if stages and agent == "stride":
        print("tfs walk: speed_stages are basic patterns of the balance agents: use --agent balance or --no-agent",
              file=sys.stderr)
        return 2
    if agent == "balance":
        from tfs_learning.balance_runner import hook_from_policy

        try:  # refused here, in one line, before any process starts
            first_policy, policy_dir = args.policy, None
            if stages:
                from tfs_learning.balance_runner import scenario_policies

                first_policy, policy_dir = scenario_policies(args.policy, sc.name, robot, pattern)  # type: ignore[union-attr]
            agent_hook = hook_from_policy(first_policy, robot, pattern, stages, policy_dir)
        except ValueError as err:
            print(f"tfs walk: {err}", file=sys.stderr)
            return 2
        trained_with = agent_hook.agent.heading_gain  # type: ignore[union-attr]
        if trained_with != heading_gain:
            print(f"tfs walk: note: policy {agent_hook.policy} was trained with heading gain {trained_with:g}; "
                  f"this walk uses {heading_gain:g}", file=sys.stderr)
        if args.mode == "graph":
            agent_node = balance_agent_launch(robot, pattern, Path(str(agent_hook.policy)).resolve(), stages,
                                              policy_dir)
            agent_hook = None
    elif stages:
        from tfs_learning.balance_runner import unadjusted_stages_hook

        try:
            agent_hook = unadjusted_stages_hook(robot, pattern, stages)
        except ValueError as err:
            print(f"tfs walk: {err}", file=sys.stderr)
            return 2
    try:
        summary = walk_once(robot, terrain, pattern, v0, duration, args.push, args.seed, bag, args.mode,
                            sc.parameter_changes if sc else (), supervisor, sc.pushes if sc else (),
                            timeout_s=args.timeout, lateral=lateral, composed=args.compose, agent_hook=agent_hook,
                            agent_node=agent_node, heading_gain=heading_gain,
                            recorder_process=args.recorder_process, push_stiffness=args.push_stiffness,
                            push_posture=pattern if args.push_posture else "")
    except ValueError as err:  # a pattern that does not fit the robot (3D / planar)
        if isinstance(err, ConfigError):
            raise  # tfs's own one-line "tfs: error: FILE: FIELD: ..." (cli.main)
        print(f"tfs walk: {err}", file=sys.stderr)
        return 2
    except RuntimeError as err:
        print(f"tfs walk: {err}; bag so far: {bag}", file=sys.stderr)
        return 1
    summary = rounded(summary)
    print_gait(summary)
    if summary.get("method2_steps"):
        print(f"{'method2_step_lengths_m':26s} {[round(v, 3) for v in summary['method2_steps']]} "
              "(ground truth, the constrained steps)")
    if stages and agent_hook is not None:
        starts = agent_hook.log.stage_starts
        summary["speed_stages"] = [{"t_s": round(t, 3), "touchdown": n, "pattern": name} for t, n, name in starts]
        print(f"{'speed_stages':26s} " + (", ".join(f"{name} from touch-down {n} ({t:.2f} s)" for t, n, name in starts)
                                           or "none reached"))
    if agent == "stride":
        omegas = agent_hook.log.omega_rad_s if agent_hook is not None else graph_agent_actions(bag, "tfs_stride_agent")
        summary["stride_agent_omega_h_rad_s"] = [round(w, 3) for w in omegas]  # one a touch-down
        policy = agent_hook.policy if agent_hook is not None else agent_node.params["policy"]  # type: ignore[union-attr]
        span = f"omega_h {min(omegas):.3f}-{max(omegas):.3f} rad/s, " if omegas else ""
        print(f"{'stride_agent_decisions':26s} {len(omegas)} ({span}policy {policy})")
    elif agent == "balance":
        acts = agent_hook.log.action if agent_hook is not None else graph_agent_actions(bag)
        policy = agent_hook.policy if agent_hook is not None else agent_node.params["policy"]  # type: ignore[union-attr]
        print(f"{'balance_agent_decisions':26s} {len(acts)} (action mean {sum(acts) / max(len(acts), 1):+.4f}, "
              f"policy {policy})")
    if summary.get("applied_changes"):
        print(f"{'parameter_changes':26s} {len(summary['applied_changes'])} applied")
    if summary.get("recording"):
        lost = ", ".join(f"{name} {n}" for name, n in summary["recording"].items())
        print(f"{'recording_losses':26s} {lost} (messages missing from the bag)")
    print(f"bag: {bag}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(summary, indent=2))
    if summary.get("failure"):
        print(f"tfs walk: {summary['failure']}; bag so far: {bag}", file=sys.stderr)
        return 1
    return 1 if summary["fell"] else 0


def heading_gain_arg(text: str) -> float:
    """argparse type of ``--heading-gain`` (tfs walk, tfs train balance)."""
    try:
        return check_heading_gain(finite_float(text))
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("walk", help="one walking episode (in-process or as a ROS 2 graph), recorded and summarised")
    p.add_argument("scenario", nargs="?", help="scenario name or YAML (ros2_ws/scenarios/); options override it")
    add_walk_options(p, defaults=False)
    p.add_argument("--v0", type=finite_float, default=None, help="initial forward trunk speed, m/s (default 0.8)")
    p.add_argument("--start-hip-roll", type=finite_float, default=None, metavar="RAD",
                   help="3D: stance hip roll at the first touch-down, trunk over the stance foot positive (default 0)")
    p.add_argument("--start-roll-rate", type=finite_float, default=None, metavar="RAD_S",
                   help="3D: its rate then (default: the pattern file's start_roll_rate_rad_s when it names "
                        "one, else the robot's natural rate for the pattern, initial_state_3d; the thesis's "
                        "HOAP-I start is 1.32, 6.3.1)")
    p.add_argument("--heading-gain", type=heading_gain_arg, default=None, metavar="G",
                   help="3D: heading hold, the swing hip yaw per rad of heading error (0 .. 1; default the "
                        "scenario's, else 0: eq 6.7, hip yaws at 0; the README's 3D walks use 0.5)")
    p.add_argument("--no-supervisor", action="store_true", help="no gait-event supervisor (thesis ch. 5)")
    p.add_argument("--bag", type=Path, help="bag directory (default bags/<UTC time>_walk)")
    p.add_argument("--json", type=Path, help="also write the summary as JSON")
    p.add_argument("--agent", choices=("none", "balance", "stride"), default=None,
                   help="balance: a frontal balance agent chooses the frontal parameter at each touch-down "
                        "(thesis 6.3, 7.2; --mode graph: the /tfs_balance_agent node); stride: the stride-"
                        "frequency agent chooses omega_h at each touch-down (5.1; --mode graph: "
                        "/tfs_stride_agent); learning off; default the scenario's agent, else none")
    p.add_argument("--push-stiffness", action="store_true",
                   help="planar: the stance knee's gains 1.75 times while the push-force observer senses a push "
                        "(beyond the thesis; tfs_controller/config/push_stiffness.yaml; in the graph the controller's)")
    p.add_argument("--push-posture", action="store_true",
                   help="planar: walk each sensed push as its equivalent slope's posture (beyond the thesis; "
                        "tfs_controller/config/push_posture.yaml; in the graph the controller's)")
    p.add_argument("--no-agent", action="store_true", help="no learner, whatever the scenario names (the baseline)")
    p.add_argument("--policy", default=None, metavar="FILE",
                   help="--agent balance|stride: its policy (default the shipped one for the robot and pattern)")
    p.add_argument("--compose", action="store_true",
                   help="--mode graph: bridge and controller as two nodes in one process, the tick handed "
                        "over by a function call (every topic still published and recorded)")
    p.add_argument("--recorder-process", action="store_true",
                   help="--mode graph: the recorder as a process of its own (default: in the bridge's "
                        "process, which hands it the per-tick topics by call)")
    p.add_argument("--timeout", type=positive_float, metavar="S",
                   help="--mode graph: give up after this much wall time (s), exit 1")
    p.set_defaults(func=_walk)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(prog="tfs")
    register(parser.add_subparsers(dest="command", required=True))
    ns = parser.parse_args()
    sys.exit(ns.func(ns))

"""``tfs sweep v0|omega|scale|speed|slope``: converging initial speeds and stable adjustment ranges.

- ``v0``: the basin of initial speeds that converge (thesis fig. 4.7);
- ``omega``: instantaneous stride-frequency changes while walking (table 5.1):
  after ``--change-at`` seconds omega_h jumps to each value;
- ``scale``: the same with R_I = R_II (table 5.4);
- ``speed``: omega x scale grid; the fastest and slowest stable mean speeds (table 5.6);
- ``slope``: c_h, c_k per slope by walking episodes (tfs_controller.posture_search) and
  their cubic regressions (eqs 5.16-5.17), written to ``--out`` (or, with
  ``--replace-shipped``, to the shipped config/slope_regression.yaml).

A change counts as stable when the robot does not fall, its touch-down speeds
converge to a limit cycle and it still walks forward (last steps longer than
``MIN_STEP_M``).

One in-process episode per initial speed, on the episode runner
(mujoco_bridge.runner: 2 local worker processes by default, the machine is
shared; ``--backend ray [--address ADDR]`` for a Ray cluster), with progress on
stderr, not recorded: the sweep judges convergence from the
touch-down speeds the episode measured, with the same test as the walk
summary (gait_summary.limit_cycle_period). Writes the JSON and, next to it,
a PNG of forward speed against time for every v0 (like fig. 4.7).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from mujoco_bridge.cli.argtypes import finite_float, nonnegative_float, positive_float
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.pushes import parse_push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.scenario import ParameterChange
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.progress import Progress
from mujoco_bridge.runner import add_runner_options, check_runner_args, run_batch
from tfs_controller.cli.posture_cmd import EQUALS_FORM, format_triple
from tfs_controller.cli.posture_cmd import grid_triple as _triple
from tfs_controller.cli.walk_cmd import add_walk_options
from tfs_controller.episode import PATTERN_NODE, run_episode
from tfs_controller.gait_summary import CYCLE_TOLERANCE, LAST_STEPS, limit_cycle_period
from tfs_controller.posture_search import MIN_STEP_M
from tfs_pattern_gen.core.pattern_file import load_pattern


def steps_to_converge(speeds: list[float], period: int | None, tol: float = CYCLE_TOLERANCE) -> int | None:
    """First step from which every touch-down speed stays within ``tol`` of the final cycle's."""
    if period is None:
        return None
    v = np.asarray(speeds, dtype=float)
    final = [float(np.mean(v[-LAST_STEPS:][k::period])) for k in range(period)]
    # Each step compared with the final value of its own parity (the same value for a 1-step cycle).
    ref = np.array([final[(i - v.size) % period] for i in range(v.size)])
    ok = np.abs(v - ref) <= tol * ref
    bad = np.flatnonzero(~ok)
    return int(bad[-1] + 1) if bad.size else 0


def _one(job: dict[str, Any]) -> dict[str, Any]:
    robot = load_robot(job["robot"])
    pf = load_pattern(job["pattern"])
    changes = [ParameterChange(job.get("change_at", 0.0), PATTERN_NODE, k, v)
               for k, v in job.get("changes", {}).items()]
    tick_hook = None
    if job.get("push_posture") or job.get("policy") or job.get("push_stiffness"):
        # tfs_learning's stride agent, push posture and the push stiffness reflex (issue 13), which
        # run on its stride sensing; imported only when asked for.
        from tfs_controller.core.push_posture import push_posture_for
        from tfs_controller.core.push_stiffness import PushStiffness
        from tfs_learning.stride_runner import StrideAgentHook, load_stride_policy

        agent = load_stride_policy(job["policy"], robot, job["pattern"])[0] if job.get("policy") else None
        posture = push_posture_for(robot, job["pattern"]) if job.get("push_posture") else None
        stiffness = PushStiffness() if job.get("push_stiffness") else None
        tick_hook = StrideAgentHook(agent, robot, posture=posture, stiffness=stiffness)
    res = run_episode(robot, parse_terrain(job["terrain"]), pf.pattern, job["v0"], job["duration"],
                      [parse_push(s) for s in job["push"]], job["seed"], None, slope_rad=pf.slope_rad,
                      parameter_changes=changes, tick_hook=tick_hook)
    period = None if res.fell else limit_cycle_period(res.touchdown_speeds_mps)
    steps = res.touchdown_step_lengths_m[-4:]
    forward = bool(steps) and min(steps) > MIN_STEP_M
    t_from = job.get("change_at", 0.0) + 0.5 * (job["duration"] - job.get("change_at", 0.0))
    late = [v for t, v in zip(res.trace_t_s, res.trace_vx_mps, strict=True) if t >= t_from]
    return {
        "value": job.get("value", job["v0"]),
        "stable": period is not None and forward,
        "steady_speed_mps": float(np.mean(late)) if late else None,
        "step_length_m": float(np.mean(steps)) if steps else None,
        "v0_mps": job["v0"],
        "converged": period is not None,
        "limit_cycle_period_steps": period,
        "steps_to_converge": steps_to_converge(res.touchdown_speeds_mps, period),
        "fell": res.fell,
        "fall_time_s": res.fall_time_s,
        "fall_reason": res.fall_reason,
        "steps": res.touchdowns,
        "mean_speed_mps": res.distance_m / res.sim_time_s if res.sim_time_s > 0 else 0.0,
        "touchdown_speeds_mps": res.touchdown_speeds_mps,
        "trace_t_s": res.trace_t_s,
        "trace_vx_mps": res.trace_vx_mps,
    }


def converging_range(rows: list[dict[str, Any]]) -> list[float] | None:
    """[lowest, highest] v0 of the contiguous converging run that holds the most speeds."""
    best: list[float] = []
    run: list[float] = []
    for r in sorted(rows, key=lambda r: r["v0_mps"]):
        run = [*run, r["v0_mps"]] if r["converged"] else []
        if len(run) > len(best):
            best = run
    return [best[0], best[-1]] if best else None


def plot(rows: list[dict[str, Any]], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 5))
    cmap = plt.get_cmap("viridis")
    for i, r in enumerate(rows):
        style = "-" if r["converged"] else ":"
        ax.plot(r["trace_t_s"], r["trace_vx_mps"], style, lw=0.8, color=cmap(i / max(len(rows) - 1, 1)),
                label=f"v0 {r['v0_mps']:.2f}" + ("" if r["converged"] else " (no)"))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("trunk forward speed (m/s)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def stable_range(rows: list[dict[str, Any]]) -> list[float] | None:
    """[lowest, highest] value of the contiguous stable run that holds the most values."""
    best: list[float] = []
    run: list[float] = []
    for r in sorted(rows, key=lambda r: r["value"]):
        run = [*run, r["value"]] if r["stable"] else []
        if len(run) > len(best):
            best = run
    return [best[0], best[-1]] if best else None


def _speed_range(rows: list[dict[str, Any]]) -> str:
    speeds = [r["steady_speed_mps"] for r in rows if r["stable"] and r["steady_speed_mps"] is not None]
    return f"stable speeds {min(speeds):.3f}-{max(speeds):.3f} m/s" if speeds else "stable none yet"


def _run(args: argparse.Namespace, jobs: list[dict[str, Any]], desc: str,
         best: Callable[[list[dict[str, Any]]], str]) -> list[dict[str, Any]]:
    """The sweep's episodes on the runner (``--backend``), in job order, with progress: episodes
    done, time left and ``best`` of the rows finished so far."""
    done: list[dict[str, Any]] = []
    with Progress(len(jobs), desc) as bar:
        def tick(_i: int, row: dict[str, Any]) -> None:
            done.append(row)
            bar.set_best(best(done))
            bar.update()
        return run_batch(_one, jobs, args.backend, args.workers, args.address, tick)


def _values(args: argparse.Namespace) -> list[float]:
    """--from to --to in steps of --step, either way (--from -10 --to -60: -10, -20, ...)."""
    step = args.step if args.to >= args.from_ else -args.step
    n = round((args.to - args.from_) / step) + 1
    return [round(args.from_ + i * step, 6) for i in range(n)]


def _sweep_adjustment(args: argparse.Namespace) -> int:
    """omega / scale / speed: instantaneous changes while walking (tables 5.1, 5.4, 5.6)."""
    base = dict(robot=args.robot, terrain=args.terrain, pattern=args.pattern, v0=args.v0, duration=args.duration,
                push=args.push, seed=args.seed, change_at=args.change_at)
    grid: list[dict[str, float]]
    if args.what == "omega":
        grid = [{"omega_h_rad_s": w} for w in _values(args)]
    elif args.what == "scale":
        grid = [{"R_I": r, "R_II": r} for r in _values(args)]
    else:
        scales = [float(v) for v in args.scales.split(",")]
        grid = [{"omega_h_rad_s": w, "R_I": r, "R_II": r} for w in _values(args) for r in scales]
    jobs = [dict(base, changes=g, value=next(iter(g.values())) if args.what != "speed" else i)
            for i, g in enumerate(grid)]
    rows = _run(args, jobs, f"sweep {args.what}", _speed_range if args.what == "speed"
                else lambda done: f"stable {stable_range(done) or 'none yet'}")
    for g, r in zip(grid, rows, strict=True):
        r["changes"] = g
        print(f"{' '.join(f'{k} {v:g}' for k, v in g.items()):32s} stable {r['stable']!s:5}  fell {r['fell']!s:5}  "
              f"speed {r['steady_speed_mps'] if r['steady_speed_mps'] is None else round(r['steady_speed_mps'], 3)}"
              f"  step {r['step_length_m'] if r['step_length_m'] is None else round(r['step_length_m'], 3)}")
    out: dict[str, Any] = {"sweep": args.what, "robot": args.robot, "terrain": args.terrain, "pattern": args.pattern,
                           "v0_mps": args.v0, "change_at_s": args.change_at, "duration_s": args.duration}
    if args.what == "speed":
        speeds = [r["steady_speed_mps"] for r in rows if r["stable"] and r["steady_speed_mps"] is not None]
        out["speed_range_mps"] = [min(speeds), max(speeds)] if speeds else None
        print(f"slowest / fastest stable speed: {out['speed_range_mps']}")
    else:
        out["stable_range"] = stable_range(rows)
        print(f"stable range ({args.what}): {out['stable_range']}")
    out["results"] = [{k: v for k, v in r.items() if not k.startswith("trace")} for r in rows]
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(out, indent=2))
    print(f"json: {args.json}")
    return 0


def largest_survived(rows: list[dict[str, Any]]) -> float | None:
    """The largest push force (by magnitude) walked through with every smaller one of the sweep."""
    best = None
    for r in sorted(rows, key=lambda r: abs(r["value"])):
        if r["fell"]:
            break
        best = r["value"]
    return best


def push_start_at_phase(args: argparse.Namespace) -> float:
    """The push start at ``--at-phase`` P of the first step from ``--change-at``: its touch-down
    plus P step periods, both read from the unpushed walk (each push then meets the same posture)."""
    if not 0.0 <= args.at_phase < 1.0:
        raise ConfigError("--at-phase", "value", f"must be in [0, 1) of a step, got {args.at_phase}")
    pf = load_pattern(args.pattern)
    res = run_episode(load_robot(args.robot), parse_terrain(args.terrain), pf.pattern, args.v0,
                      args.change_at + 3.0, [parse_push(s) for s in args.push], args.seed, None,
                      slope_rad=pf.slope_rad)
    later = [t for t in res.touchdown_times_s if t >= args.change_at]
    if len(later) < 2:
        raise ConfigError("--at-phase", "value", f"the unpushed walk has no whole step after {args.change_at} s "
                          f"({'it fell' if res.fell else 'too few touch-downs'})")
    start = later[0] + args.at_phase * (later[1] - later[0])
    print(f"push start {start:.4f} s: phase {args.at_phase:g} of the step from the touch-down at {later[0]:.3f} s "
          f"(period {later[1] - later[0]:.3f} s)")
    return round(start, 6)


def _sweep_push(args: argparse.Namespace) -> int:
    """push: one push of each force (N, the sign its direction) for ``--push-duration-s`` from
    ``--change-at``; each episode walks on ``--duration`` s after the push ends. ``--agent stride``:
    with the stride agent of a policy (learning off, as ``tfs walk --agent stride``);
    ``--push-posture`` adds the push posture of ``tfs_controller.core.push_posture``, ``--push-stiffness``
    the stance knee reflex of ``tfs_controller.core.push_stiffness``."""
    if not args.push_duration_s > 0:
        raise ConfigError("--push-duration-s", "value", f"must be > 0, got {args.push_duration_s}")
    t0 = args.change_at if args.at_phase is None else push_start_at_phase(args)
    t1 = t0 + args.push_duration_s
    forces = _values(args)
    policy = None
    if args.agent == "stride":
        from tfs_learning.stride_runner import load_stride_policy

        try:  # refused in one line before any episode runs
            policy = str(load_stride_policy(args.policy, load_robot(args.robot), args.pattern)[1])
        except ValueError as err:
            raise ConfigError("--policy", "file", str(err)) from None
    elif args.policy is not None:
        raise ConfigError("--policy", "value", "a policy needs --agent stride")
    if args.push_posture:
        from tfs_controller.core.push_posture import push_posture_for

        try:
            push_posture_for(load_robot(args.robot), args.pattern)
        except ValueError as err:
            raise ConfigError("--push-posture", "pattern", str(err)) from None
    if args.push_stiffness and load_robot(args.robot).is_3d:
        raise ConfigError("--push-stiffness", "robot", f"{args.robot} is 3D; the push-force observer is planar")
    jobs = [dict(robot=args.robot, terrain=args.terrain, pattern=args.pattern, v0=args.v0, duration=t1 + args.duration,
                 push=[*args.push, f"{t0}:{t1}:{f}"], seed=args.seed, value=f, push_posture=args.push_posture,
                 push_stiffness=args.push_stiffness, policy=policy)
            for f in forces]
    rows = _run(args, jobs, "sweep push", lambda done: f"largest walked through {largest_survived(done)} N"
               if largest_survived(done) is not None else "none walked through yet")
    for r in rows:
        when = "" if r["fall_time_s"] is None else f"at {r['fall_time_s']:.2f} s"
        impulse_n_s = r["value"] * args.push_duration_s
        print(f"push {r['value']:+8.1f} N for {args.push_duration_s:g} s ({impulse_n_s:+7.2f} N s)  "
              f"fell {r['fell']!s:5}  {when}")
    best = largest_survived(rows)
    impulse = None if best is None else round(best * args.push_duration_s, 6)
    print(f"largest push walked through: {best} N ({impulse} N s)")
    out = {"sweep": "push", "robot": args.robot, "pattern": args.pattern, "v0_mps": args.v0, "agent": args.agent,
           "policy": policy,
           "push_posture": args.push_posture, "push_stiffness": args.push_stiffness,
           "at_phase": args.at_phase, "push_start_s": t0,
           "push_duration_s": args.push_duration_s,
           "walk_after_s": args.duration,
           "largest_force_n": best, "largest_impulse_n_s": impulse,
           "results": [{k: v for k, v in r.items() if not k.startswith("trace")} for r in rows]}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(out, indent=2))
    print(f"json: {args.json}")
    return 0


#: A cubic has 4 coefficients: with 4 slopes it interpolates them (residual 0, nothing tested), so a
#: fit that is written needs one slope more.
MIN_FIT_SLOPES = 5


def _slope_target(args: argparse.Namespace) -> Path | None:
    """Where the regressions go: ``--out``, the shipped file with ``--replace-shipped``, else nowhere."""
    from tfs_controller.core.slope_adaptation import CONFIG

    if args.out is not None and args.replace_shipped:
        raise ConfigError("--out", "value", "give --out FILE or --replace-shipped, not both")
    target = CONFIG if args.replace_shipped else args.out
    if target is not None and len(_values(args)) < MIN_FIT_SLOPES:
        raise ConfigError("--from/--to/--step", "value", f"{len(_values(args))} slopes: a cubic fit that is written "
                          f"needs at least {MIN_FIT_SLOPES} (4 coefficients and one slope to test them)")
    return target


def _sweep_slope(args: argparse.Namespace) -> int:
    """c_h, c_k per slope by walking episodes (posture_search), cubic fits (eqs 5.16-5.17).

    The fit goes to ``--out`` or, with ``--replace-shipped``, into the shipped
    config/slope_regression.yaml; without either nothing but the JSON is written."""
    import sys

    import yaml

    from tfs_controller.cli.posture_cmd import print_grid
    from tfs_controller.core.slope_adaptation import CONFIG, fit_cubic
    from tfs_controller.posture_search import PostureGrid, search_posture

    target = _slope_target(args)
    pf = load_pattern(args.pattern)
    target_speed = float(pf.meta.get("target_speed_m_s", 0.45))
    grid = PostureGrid.spanning(args.c_h, args.c_k)
    v0s = [float(v) for v in args.v0s.split(",")]
    found: list[dict[str, Any]] = []
    searches: list[dict[str, Any]] = []
    base = pf.pattern.effective_chromosome()
    reference = (float(base[15]), float(base[16]))  # the flat pattern's posture, then each slope's choice
    for deg in _values(args):
        res = search_posture(args.robot, args.pattern, deg, grid, v0s, args.duration, target_speed, reference,
                             args.workers, args.backend, args.address)
        searches.append(res.as_dict())
        print(f"slope {deg:g} deg:", file=sys.stderr)
        print_grid(res, grid)
        if res.chosen is None:
            print(f"  no cell walks at {deg:g} deg: left out of the fit", file=sys.stderr)
            continue
        c = res.chosen
        reference = (c.c_h, c.c_k)
        found.append({"slope_deg": deg, "c_h": c.c_h, "c_k": c.c_k, "robust": res.robust,
                      "mean_speed_mps": round(c.mean_speed_mps, 4),
                      "walking_cells": sum(x.walks for x in res.cells)})
        print(found[-1], file=sys.stderr)
    key = "up" if args.from_ > 0 else "down"
    out: dict[str, Any] = {"range": key, "samples": found, "searches": searches, "written_to": None}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    if len(found) < MIN_FIT_SLOPES:
        args.json.write_text(json.dumps(out, indent=1))
        print(f"{len(found)} slopes walk, a cubic needs {MIN_FIT_SLOPES}: no regression fitted; json: {args.json}")
        return 1 if target is not None else 0
    xs = [r["slope_deg"] for r in found]
    c_h, res_h = fit_cubic(xs, [r["c_h"] for r in found])
    c_k, res_k = fit_cubic(xs, [r["c_k"] for r in found])
    written = "" if target is None else (" --replace-shipped" if args.replace_shipped else f" --out {target}")
    fit = {"range_deg": [min(xs), max(xs)], "c_h": c_h, "c_k": c_k,
           "residual_c_h": res_h, "residual_c_k": res_k, "samples": found,
           "command": f"tfs sweep slope --from {args.from_:g} --to {args.to:g} --step {args.step:g} "
                      f"--pattern {args.pattern} --c-h={format_triple(args.c_h)} "
                      f"--c-k={format_triple(args.c_k)} "
                      f"--v0s {args.v0s} --duration {args.duration:g} --json {args.json}{written}"}
    print(f"{key}: c_h {c_h} (residual {res_h:.3g}), c_k {c_k} (residual {res_k:.3g})")
    if target is not None:
        # A copy of the shipped file (every other pattern and range kept) with this range replaced.
        doc = (yaml.safe_load(CONFIG.read_text()) if CONFIG.is_file() else {}) or {}
        doc.setdefault("patterns", {}).setdefault(args.pattern, {})[key] = fit
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text("# c_h, c_k per slope (thesis 5.3, eqs 5.16-5.17 for this robot), written by tfs sweep "
                          "slope.\n" + yaml.safe_dump(doc, sort_keys=False))
        out["written_to"] = str(target)
        print(f"regressions: {target}")
    else:
        print("regressions not written (give --out FILE, or --replace-shipped for the shipped file)")
    args.json.write_text(json.dumps({**out, **fit}, indent=1))
    print(f"json: {args.json}")
    return 0


def _sweep(args: argparse.Namespace) -> int:
    check_runner_args(args.backend, args.workers, args.address)
    if args.what != "push" and (args.agent != "none" or args.policy is not None):
        raise ConfigError("--agent", "value", f"a learner takes part in `tfs sweep push` only, not {args.what}")
    if args.what == "slope":
        return _sweep_slope(args)
    if args.what == "push":
        return _sweep_push(args)
    if args.what != "v0":
        return _sweep_adjustment(args)
    n = round((args.to - args.from_) / args.step) + 1
    v0s = [round(args.from_ + i * args.step, 6) for i in range(n)]
    jobs = [dict(robot=args.robot, terrain=args.terrain, pattern=args.pattern, v0=v, duration=args.duration,
                 push=args.push, seed=args.seed) for v in v0s]
    rows = _run(args, jobs, "sweep v0", lambda done: f"converging {converging_range(done) or 'none yet'}")
    rng = converging_range(rows)
    for r in rows:
        print(f"v0 {r['v0_mps']:5.2f}  converged {r['converged']!s:5}  cycle {r['limit_cycle_period_steps']}  "
              f"after {r['steps_to_converge']} steps  steps {r['steps']}  fell {r['fell']}")
    print(f"converging range: {rng}")
    out = {"sweep": "v0", "robot": args.robot, "terrain": args.terrain, "pattern": args.pattern,
           "duration_s": args.duration, "converging_range_mps": rng,
           "results": [{k: v for k, v in r.items() if not k.startswith("trace")} for r in rows]}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(out, indent=2))
    png = args.json.with_suffix(".png")
    plot(rows, png, f"{args.pattern} on {args.robot}, {args.terrain}: forward speed per initial speed")
    print(f"json: {args.json}\nplot: {png}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="sweep over walking episodes: v0 basin, omega / scale ranges, speed range")
    p.add_argument("what", choices=("v0", "omega", "scale", "speed", "slope", "push"),
                   help="the swept quantity (speed: omega x scales; slope: c_h, c_k optimised per slope DEG; "
                        "push: force N, signed)")
    p.add_argument("--from", dest="from_", type=finite_float, required=True, help="first value (m/s, rad/s or R)")
    p.add_argument("--to", type=finite_float, required=True, help="last value")
    p.add_argument("--step", type=positive_float, required=True, help="increment")
    p.add_argument("--v0", type=finite_float, default=0.8, help="omega/scale/speed: initial speed (default 0.8 m/s)")
    p.add_argument("--change-at", type=nonnegative_float, default=4.0,
                   help="omega/scale/speed: time of the change; push: the push's start (s)")
    p.add_argument("--push-duration-s", type=positive_float, default=0.25, help="push: how long each push lasts (s)")
    p.add_argument("--at-phase", type=finite_float, default=None,
                   help="push: start each push at this phase (0 <= P < 1) of the first step from --change-at "
                        "(its touch-down plus P periods, from the unpushed walk)")
    p.add_argument("--push-posture", action="store_true",
                   help="push: walk each sensed push as its equivalent slope (the pattern's slope regressions, "
                        "tfs_controller.core.push_posture; force from the push-force observer)")
    p.add_argument("--push-stiffness", action="store_true",
                   help="push: the stance knee's gains 1.75 times while the push-force observer senses a push "
                        "(beyond the thesis; tfs_controller/config/push_stiffness.yaml)")
    p.add_argument("--agent", choices=("none", "stride"), default="none",
                   help="push: stride, the stride-frequency agent chooses omega_h at each touch-down (thesis 5.1, "
                        "learning off); none (default): the basic pattern")
    p.add_argument("--policy", default=None, metavar="FILE",
                   help="push, --agent stride: its policy (default the shipped one for the robot and pattern)")
    p.add_argument("--scales", default="0.7,0.8,1.0,1.2,1.3", help="speed: R values crossed with the omegas")
    p.add_argument("--c-h", type=_triple, default=(-0.3, 0.15, 0.05),
                   help=f"slope: c_h grid FIRST:LAST:STEP (rad); {EQUALS_FORM}")
    p.add_argument("--c-k", type=_triple, default=(0.0, 0.4, 0.1), help="slope: c_k grid FIRST:LAST:STEP (rad)")
    p.add_argument("--v0s", default="0.5,0.8", help="slope: initial speeds every posture must walk from (m/s)")
    p.add_argument("--out", type=Path, help="slope: write the regressions to this YAML (a copy of the shipped "
                   "config/slope_regression.yaml with this pattern's range replaced)")
    p.add_argument("--replace-shipped", action="store_true",
                   help="slope: write the regressions into the shipped config/slope_regression.yaml")
    add_walk_options(p, graph_mode=False)
    add_runner_options(p, workers=True)
    p.add_argument("--json", type=Path, required=True, help="results JSON (the PNG goes next to it)")
    p.set_defaults(func=_sweep)

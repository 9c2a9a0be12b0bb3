"""``tfs sweep v0``: the basin of initial speeds that converge (thesis fig. 4.7).

One in-process episode per initial speed, in parallel (2 worker processes,
the machine is shared), not recorded: the sweep judges convergence from the
touch-down speeds the episode measured, with the same test as the walk
summary (gait_summary.limit_cycle_period). Writes the JSON and, next to it,
a PNG of forward speed against time for every v0 (like fig. 4.7).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
from pathlib import Path
from typing import Any

import numpy as np

from mujoco_bridge.core.pushes import parse_push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.cli.walk_cmd import add_walk_options
from tfs_controller.episode import run_episode
from tfs_controller.gait_summary import CYCLE_TOLERANCE, LAST_STEPS, limit_cycle_period
from tfs_pattern_gen.core.pattern_file import load_pattern

WORKERS = 2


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
    res = run_episode(robot, parse_terrain(job["terrain"]), pf.pattern, job["v0"], job["duration"],
                      [parse_push(s) for s in job["push"]], job["seed"], None, slope_rad=pf.slope_rad)
    period = None if res.fell else limit_cycle_period(res.touchdown_speeds_mps)
    return {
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


def _sweep(args: argparse.Namespace) -> int:
    if args.mode == "graph":
        print("graph mode: not yet")
        return 2
    n = round((args.to - args.from_) / args.step) + 1
    v0s = [round(args.from_ + i * args.step, 6) for i in range(n)]
    jobs = [dict(robot=args.robot, terrain=args.terrain, pattern=args.pattern, v0=v, duration=args.duration,
                 push=args.push, seed=args.seed) for v in v0s]
    with multiprocessing.get_context("fork").Pool(WORKERS) as pool:
        rows = pool.map(_one, jobs)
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
    p = sub.add_parser("sweep", help="sweep a parameter over walking episodes (v0: the converging basin)")
    p.add_argument("what", choices=("v0",), help="the swept quantity")
    p.add_argument("--from", dest="from_", type=float, required=True, help="first value (m/s)")
    p.add_argument("--to", type=float, required=True, help="last value (m/s)")
    p.add_argument("--step", type=float, required=True, help="increment (m/s)")
    add_walk_options(p)
    p.add_argument("--json", type=Path, required=True, help="results JSON (the PNG goes next to it)")
    p.set_defaults(func=_sweep)

"""``tfs bench``: speed against the physical limit (raw MuJoCo) and of each layer, measured in one run.

Every figure is measured now, on this machine, by running the real code: the
ratios (overheads, speed-ups) compare runs made seconds apart in the same
process, which is what survives a shared, noisy machine.
"""

from __future__ import annotations

import math
import os
import platform
import shutil
import statistics
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from mujoco_bridge.core.mjcf import build_model, home_qpos
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain

GOALS: dict[str, tuple[str, float]] = {
    "graph_composed_rtf": (">=", 3.0),  # issue #15
    "inproc_rtf": (">=", 10.0),
    "inproc_rtf_3d": (">=", 5.0),  # issue #12: a 3D in-process recorded walk
    "inproc_overhead_ratio": ("<=", 3.0),
    "graph_rtf": (">=", 1.0),
    "graph_late_commands": ("<=", 0.0),
    "recorder_overhead_ratio": ("<=", 1.1),
    "ga_full_run_s": ("<=", 30.0),
    "ga_vectorised_speedup": (">=", 10.0),
}


@dataclass(frozen=True)
class BenchPlan:
    mujoco_steps: int
    inproc_sim_s: float
    graph_sim_s: float
    ga_evals_repeats: int
    ga_vs_cmaes_pop: int
    ga_vs_cmaes_gens: int
    ga_vs_cmaes_seeds: tuple[int, ...]
    inproc_repeats: int  # the in-process figures: the median of this many (raw, recorded, unrecorded) runs
    graph_repeats: int  # the graph figures: the median of this many runs (issue #15: graph_rtf's of 3)


QUICK = BenchPlan(20_000, 4.0, 3.0, 5, 40, 40, (1,), 1, 1)
FULL = BenchPlan(200_000, 20.0, 10.0, 20, 150, 250, (1, 2, 3), 3, 3)


def _median_of_runs(run: Callable[[int], dict[str, float]], repeats: int) -> dict[str, float]:
    """``run(k)`` for k in 0..repeats-1: each figure's median, but late commands the most of any
    run and a recorded fraction the least (a goal of 0 late commands, every message, holds in
    every run or not at all)."""
    runs = [run(k) for k in range(repeats)]
    out: dict[str, float] = {}
    for name in runs[0]:
        values = [r[name] for r in runs]
        if "late_commands" in name:
            out[name] = max(values)
        elif name.endswith("recorded_fraction"):
            out[name] = min(values)
        else:
            out[name] = statistics.median(values)
    return out


def machine() -> dict[str, Any]:
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cores": os.cpu_count(), "cpu": model, "python": platform.python_version(),
            "mujoco": mujoco.__version__, "load_average_1min": os.getloadavg()[0]}


def mujoco_steps_per_s(n_steps: int, robot_name: str = "nusbip") -> float:
    """Raw ``mj_step`` rate of the robot on flat ground with zero torques, from standing."""
    robot, terrain = load_robot(robot_name), parse_terrain("flat")
    model = build_model(robot, terrain)
    data = mujoco.MjData(model)
    data.qpos[:] = home_qpos(robot, terrain)
    t0 = time.perf_counter()
    for _ in range(n_steps):
        mujoco.mj_step(model, data)
    return n_steps / (time.perf_counter() - t0)


def inproc_walk(sim_s: float, steps_per_s: float, work: Path, robot_name: str = "nusbip",
                pattern_name: str = "x_sym", v0: float = 0.8, suffix: str = "", repeats: int = 1) -> dict[str, float]:
    """A flat walk in one process, as ``tfs walk`` runs it (recorded), and unrecorded
    (nusbip's x_sym; with ``suffix`` "_3d", hoap1's hoap1_fit). With ``repeats`` > 1 the raw
    MuJoCo rate (first: ``steps_per_s``) and both walks are measured again, one after the other,
    ``repeats`` times, and each figure is the median: the host's speed moves within a minute."""
    # The recording modules imported before the clock starts: rclpy's import is half a second of
    # its own, once per process, and not the walk's.
    import mujoco_bridge.block_recorder  # noqa: F401
    from tfs_controller.episode import run_episode
    from tfs_pattern_gen.core.pattern_file import load_pattern

    robot, terrain, pf = load_robot(robot_name), parse_terrain("flat"), load_pattern(pattern_name)
    physics_steps = round(sim_s / 0.0005)  # the episode's 2 kHz physics
    runs: list[dict[str, float]] = []
    for k in range(repeats):
        rate = steps_per_s if k == 0 else mujoco_steps_per_s(physics_steps // 4, robot_name)
        bag = work / f"inproc_bag{suffix}" if k == 0 else work / f"inproc_bag{suffix}_{k}"
        t0 = time.perf_counter()
        res = run_episode(robot, terrain, pf.pattern, v0, sim_s, bag_dir=bag, frontal=pf.frontal)
        recorded = time.perf_counter() - t0
        if res.fell:
            raise RuntimeError(f"the bench walk of {robot_name} fell at {res.fall_time_s} s")
        t0 = time.perf_counter()
        run_episode(robot, terrain, pf.pattern, v0, sim_s, bag_dir=None, frontal=pf.frontal)
        unrecorded = time.perf_counter() - t0
        raw = physics_steps / rate
        runs.append({
            f"inproc_rtf{suffix}": res.sim_time_s / recorded,
            f"inproc_overhead_ratio{suffix}": recorded / raw,
            f"inproc_rtf_unrecorded{suffix}": res.sim_time_s / unrecorded,
            f"inproc_overhead_ratio_unrecorded{suffix}": unrecorded / raw,
        })
    return {name: statistics.median(r[name] for r in runs) for name in runs[0]}


def _bridge_rtf(lines: list[str]) -> tuple[float, int]:
    for line in reversed(lines):
        if "real-time factor" in line and "late commands" in line:
            rtf = float(line.split("real-time factor", 1)[1].split(",")[0])
            late = int(line.split("late commands", 1)[1].split(",")[0].split()[0])  # "N (slowest ...)"
            return rtf, late
    raise RuntimeError("the bridge did not report its real-time factor")


def graph_walk(sim_s: float, work: Path, scenario: str = "walk", suffix: str = "",
               unrecorded: bool = True, run: int = 0) -> dict[str, float]:
    """The lockstep walking graph (bridge, pattern generator, controller, supervisor, recorder),
    with and without the recorder; the bridge measures its real-time factor from tick 0 to the
    end. ``suffix`` "_3d": the walk_hoap1 scenario, recorded only."""
    from mujoco_bridge.cli.launch_cmd import launch_scenario
    from mujoco_bridge.core.scenario import load_scenario
    from mujoco_bridge.run_summary import bridge_report

    sc = load_scenario(scenario)
    sc = type(sc)(**{**sc.__dict__, "duration_s": sim_s})
    out: dict[str, float] = {}
    for record in (True, False) if unrecorded else (True,):
        result, bag = launch_scenario(sc, work / f"graph_bag{suffix}_{record}_{run}", timeout_s=600, record=record)
        if result.exit_code != 0:
            raise RuntimeError(f"graph run failed (exit {result.exit_code})")
        rtf, late = _bridge_rtf(result.lines["mujoco_bridge"])
        if record:
            out[f"graph_rtf{suffix}"] = rtf
            out[f"graph_late_commands{suffix}"] = late
            if not suffix:
                out["graph_control_hz"] = float(bridge_report(bag).get("control_rate_hz", "nan"))
        else:
            out[f"graph_rtf_unrecorded{suffix}"] = rtf
    if unrecorded:
        out[f"recorder_overhead_ratio{suffix}"] = out[f"graph_rtf_unrecorded{suffix}"] / out[f"graph_rtf{suffix}"]
    return out


def composed_walk(sim_s: float, work: Path, run: int = 0) -> dict[str, float]:
    """The walking graph with bridge and controller composed in one process (``--compose``),
    recorded: its real-time factor and the share of per-tick messages the recorder kept."""
    from mujoco_bridge.cli.launch_cmd import launch_scenario
    from mujoco_bridge.core.scenario import load_scenario
    from mujoco_bridge.run_summary import summarize

    sc = load_scenario("walk")
    sc = type(sc)(**{**sc.__dict__, "duration_s": sim_s})
    result, bag = launch_scenario(sc, work / f"graph_bag_composed_{run}", timeout_s=600, composed=True)
    if result.exit_code != 0:
        raise RuntimeError(f"composed graph run failed (exit {result.exit_code})")
    rtf, late = _bridge_rtf(result.lines["mujoco_bridge"])
    topics = summarize(bag, None)["topics"]
    kept = [t["count"] / t["expected"] for t in topics.values() if t["expected"]]
    return {"graph_composed_rtf": rtf, "graph_composed_late_commands": late,
            "graph_composed_recorded_fraction": min(kept) if kept else math.nan}


def _timed(fn: Callable[[], Any], repeats: int) -> float:
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def ga_figures(plan: BenchPlan) -> dict[str, Any]:
    """Fitness evaluations per second (vectorised over the population vs one at a time),
    a full 150 x 250 GA run, and GA against CMA-ES at the same budget."""
    from tfs_pattern_gen.core.fitness import evaluate, load_bounds, load_config
    from tfs_pattern_gen.core.ga import ga_config_from_yaml, run_cmaes, run_ga

    robot, omega = load_robot("nusbip"), 4.36
    cfg = load_config("op1_walkable", step_length_m=0.33, speed_m_s=0.45)  # the project's patterns' objective
    bounds = load_bounds("op1_walkable", omega)
    rng = np.random.default_rng(0)
    pop = bounds.lower + rng.random((150, bounds.lower.size)) * (bounds.upper - bounds.lower)
    vec = _timed(lambda: evaluate(pop, omega, robot, 0.0, cfg), plan.ga_evals_repeats)
    loop = _timed(lambda: [evaluate(pop[i:i + 1], omega, robot, 0.0, cfg) for i in range(len(pop))], 2)

    def fitness_fn(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r = evaluate(p, omega, robot, 0.0, cfg)
        return r.fitness, r.penalty

    t0 = time.perf_counter()
    run_ga(fitness_fn, bounds.lower, bounds.upper, ga_config_from_yaml(pop_size=150, generations=250),
           np.random.default_rng(1))
    full = time.perf_counter() - t0
    ga_best, cma_best = [], []
    for seed in plan.ga_vs_cmaes_seeds:
        ga_cfg = ga_config_from_yaml(pop_size=plan.ga_vs_cmaes_pop, generations=plan.ga_vs_cmaes_gens)
        ga_best.append(run_ga(fitness_fn, bounds.lower, bounds.upper, ga_cfg, np.random.default_rng(seed))
                       .best_fitness)
        cma_best.append(run_cmaes(fitness_fn, bounds.lower, bounds.upper, plan.ga_vs_cmaes_pop,
                                  plan.ga_vs_cmaes_gens, seed).best_fitness)
    return {
        "ga_evals_per_s": len(pop) / vec,
        "ga_vectorised_speedup": loop / vec,
        "ga_full_run_s": full,
        "ga_vs_cmaes": {
            "budget": f"pop {plan.ga_vs_cmaes_pop} x {plan.ga_vs_cmaes_gens} generations",
            "seeds": list(plan.ga_vs_cmaes_seeds),
            "ga_median_best_fitness": float(np.median(ga_best)),
            "cmaes_median_best_fitness": float(np.median(cma_best)),
        },
    }


def analyze_figure(bag: Path) -> float:
    """Seconds of ``tfs analyze`` (plots and report included) per minute of recorded walking."""
    from mujoco_bridge.analysis.report import analyze

    t0 = time.perf_counter()
    result = analyze(bag, bag.parent / "analysis", make_plots=True)
    wall = time.perf_counter() - t0
    return wall / (float(result.summary["sim_time_s"]) / 60.0)


def run_bench(quick: bool, progress: Callable[[str], None] = print) -> dict[str, Any]:
    plan = QUICK if quick else FULL
    work = Path(tempfile.mkdtemp(prefix="tfs_bench_"))
    out: dict[str, Any] = {"quick": quick, "machine": machine()}
    try:
        progress("mujoco_steps_per_s ...")
        out["mujoco_steps_per_s"] = mujoco_steps_per_s(plan.mujoco_steps)
        progress("in-process walk ...")
        out.update(inproc_walk(plan.inproc_sim_s, out["mujoco_steps_per_s"], work, repeats=plan.inproc_repeats))
        progress("in-process 3D walk (hoap1) ...")
        out["mujoco_steps_per_s_3d"] = mujoco_steps_per_s(plan.mujoco_steps, "hoap1")
        out.update(inproc_walk(plan.inproc_sim_s, out["mujoco_steps_per_s_3d"], work, "hoap1", "hoap1_fit", 0.3,
                               "_3d", plan.inproc_repeats))
        n = plan.graph_repeats
        progress("lockstep graph ...")
        out.update(_median_of_runs(lambda k: graph_walk(plan.graph_sim_s, work, run=k), n))
        progress("composed graph ...")
        out.update(_median_of_runs(lambda k: composed_walk(plan.graph_sim_s, work, run=k), n))
        progress("lockstep 3D graph (hoap1) ...")
        out.update(_median_of_runs(lambda k: graph_walk(plan.graph_sim_s, work, "walk_hoap1", "_3d",
                                                        unrecorded=False, run=k), n))
        progress("GA ...")
        out.update(ga_figures(plan))
        progress("analysis ...")
        out["analyze_s_per_min"] = analyze_figure(work / "inproc_bag")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    out["goals"] = {
        name: {"goal": f"{op} {bound:g}", "measured": out[name],
               "met": out[name] >= bound if op == ">=" else out[name] <= bound}
        for name, (op, bound) in GOALS.items()
    }
    return out


def format_table(res: dict[str, Any]) -> str:
    m = res["machine"]
    lines = [f"machine: {m['cores']} cores, {m['cpu']}, Python {m['python']}, MuJoCo {m['mujoco']}, "
             f"load average {m['load_average_1min']:.2f}{' (quick)' if res['quick'] else ''}",
             f"{'figure':34}{'measured':>14}  goal"]
    skip = {"quick", "machine", "goals", "ga_vs_cmaes"}
    for name, value in res.items():
        if name in skip:
            continue
        goal = res["goals"].get(name)
        mark = "" if goal is None else f"  {goal['goal']}  {'met' if goal['met'] else 'MISSED'}"
        lines.append(f"{name:34}{value:>14.4g}{mark}")
    g = res["ga_vs_cmaes"]
    lines.append(f"{'ga_vs_cmaes':34}GA {g['ga_median_best_fitness']:.1f} vs CMA-ES "
                 f"{g['cmaes_median_best_fitness']:.1f} (median best fitness, {g['budget']}, seeds {g['seeds']})")
    return "\n".join(lines)

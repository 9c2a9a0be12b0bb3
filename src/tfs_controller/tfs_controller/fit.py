"""Bring-up of a biped from its robot file alone (thesis 4.2, 8: "general for robots of different
mass and inertia properties"): ``tfs fit``.

Stages, each deterministic for ``FitConfig.seed``:

1. **Targets.** The natural stride frequency (thesis 4.2, core.natural_frequency). Step length
   and speed when the user gives none: the step scaled to the leg as x_sym's is (0.33 m on
   0.6 m legs, ``STEP_PER_LEG``), speed = L0 omega_h / pi (thesis 4.2: "given the step-length
   ... the walking speed is thus specified").
2. **Pattern.** ``FitConfig.candidates`` GAOFSF runs (CMA-ES by default, the GA selectable;
   objective ``op1_walkable``), one seed each, in worker processes; every candidate is then
   walked from ``SCREEN_V0_FACTORS`` x its planned speed with the gain rule's gains
   (``screen_duration_s``), each walk scored by its surviving fraction of the time, +1 for
   walking on with steps of about the period, +1 for a one-step limit cycle, +1 for a mean
   speed within ``SPEED_TOLERANCE`` of the plan's (patterns that meet every planned target
   can still walk at half their speed); ranked (``screen_rank``) by the fewest falls from
   these speeds, then the score.
3. **Gains.** The rule (core.gains). Only when stage 4 finds no v0 with them (or when fewer
   than ``MIN_GOOD_SCREEN`` of the best-screened candidate's screening walks are good, so that its
   basin is not walked at all): a search in simulation (``gain_search.search``, strict: 30 s
   walks from the screening speeds must end in the walk summary's one-step cycle with a margin,
   ``gain_search.cycle_margin``, at a mean speed within ``SPEED_TOLERANCE`` of the plan's) on
   the best-screened candidate, "so that the step ends at the planned CG magnitude" (thesis 4.1),
   within ``gain_budget_s``; then stages 2 (screening) and 4 again with the searched gains.
4. **Basin.** 30 s walks from a grid of v0 (``V0_STEP_MPS`` apart, ``V0_GRID_FACTORS`` x the
   planned speed): the converging range (no fall, one-step limit cycle), and ``v0_mps``, the
   middle of the widest run of v0 that also walk within ``SPEED_TOLERANCE`` of the planned
   speed, so that v0 +- ``V0_MARGIN_MPS`` lie in it too. Walked for the ``BASIN_CONTENDERS``
   best-screened candidates (``screen_rank``); kept: the one with a v0 and the widest converging
   range (``basin_rank``). Four screening speeds cannot see a first step that fails from a few v0
   between them: on nusbip the best-screened pattern fell from 0.40, 0.45, 1.20 and 1.25 m/s only,
   the next two from none.

Every episode is the one ``tfs walk`` runs (the supervisor included), so the fit's verdict is
what a user sees. Outputs: ``DIR/robot.yaml`` (the input and a ``gains:`` block with
``gains_source``) and ``DIR/pattern.yaml``; ``DIR/fit_work/`` keeps every candidate pattern and
robot file tried.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mujoco_bridge.core.robot import RobotSpec, load_robot
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.runner import run_batch
from tfs_controller.core.gains import WalkingGains, derive_gains, gains_for_robot
from tfs_controller.gain_search import SPEED_TOLERANCE
from tfs_pattern_gen.core.natural_frequency import estimate_natural_frequency
from tfs_pattern_gen.core.optimise import PatternProblem, optimise_pattern, pattern_record
from tfs_pattern_gen.core.pattern_file import pattern_from_dict, save_pattern
from tfs_pattern_gen.core.planned_motion import plan_step
from tfs_pattern_gen.core.tfs import TfsPattern

STEP_PER_LEG = 0.33 / 0.6  # x_sym's step length over NUSBIP-I's leg length (section 4.2)
SCREEN_V0_FACTORS = (0.6, 1.2, 1.8, 2.6)  # screening v0 / planned speed (x_sym: touch-down ~1.7 x mean)
V0_GRID_FACTORS = (0.5, 3.5)  # the basin grid, x the planned speed
V0_STEP_MPS = 0.05
V0_MARGIN_MPS = 0.15  # v0 +- this must walk too
BASIN_CONTENDERS = 3  # best-screened candidates whose v0 basin is walked (the widest is kept)
MIN_GOOD_SCREEN = 2  # good screening walks (of SCREEN_V0_FACTORS) before the rule's basin is walked
WORKERS = 2  # the machine has 2 cores
BASIN_KEYS = ("fell", "fall_time_s", "steps", "mean_speed_mps", "limit_cycle_period_steps", "step_length_m")

Progress = Callable[[str, int], Callable[[], None]]  # (stage, total) -> tick


@dataclass(frozen=True)
class FitConfig:
    terrain: str = "flat"
    step_length_m: float | None = None
    speed_mps: float | None = None
    seed: int = 0
    optimizer: str = "cmaes"
    objective: str = "op1_walkable"
    candidates: int = 6
    pop_size: int | None = None  # None: config/gaofsf.yaml's (150)
    generations: int | None = None  # None: 250
    screen_duration_s: float = 15.0
    walk_duration_s: float = 30.0
    gain_budget_s: float = 300.0
    workers: int = WORKERS
    backend: str = "local"  # the episode runner's (mujoco_bridge.runner): local or ray
    address: str | None = None  # ray: the cluster's head (None: a local Ray instance)


@dataclass(frozen=True)
class Targets:
    step_length_m: float
    speed_mps: float
    omega_h_rad_s: float
    natural_step_period_s: float
    source: str


@dataclass
class Candidate:
    seed: int
    record: dict[str, Any]  # the pattern file's fields
    planned_speed_mps: float
    screen_score: float = -1.0
    screen: list[dict[str, Any]] = field(default_factory=list)

    @property
    def pattern(self) -> TfsPattern:
        return pattern_from_dict(self.record, f"candidate seed {self.seed}").pattern


@dataclass
class FitReport:
    """What ``tfs fit`` found, and what it tried (also when it failed)."""

    robot: str
    ok: bool
    targets: Targets
    candidates: list[Candidate]
    chosen: Candidate | None
    gain_source: str
    gains: WalkingGains
    basin: list[dict[str, Any]] = field(default_factory=list)
    converging_v0_mps: list[float] | None = None
    v0_mps: float | None = None
    reason: str = ""
    wall_time_s: float = 0.0


def targets_for(robot: RobotSpec, step_length_m: float | None, speed_mps: float | None) -> Targets:
    """Stage 1 (module docstring): omega_h, L0 and speed, the user's where given."""
    leg = robot.thigh.length_m + robot.shank.length_m
    if step_length_m is None and speed_mps is not None:
        nat = estimate_natural_frequency(robot, STEP_PER_LEG * leg)
        step = speed_mps * math.pi / nat.omega_h_rad_s
        return Targets(step, speed_mps, nat.omega_h_rad_s, nat.natural_step_period_s,
                       "speed given; natural frequency; step = speed pi / omega_h")
    step = step_length_m if step_length_m is not None else STEP_PER_LEG * leg
    nat = estimate_natural_frequency(robot, step)
    if speed_mps is not None:  # both given: they set the frequency
        return Targets(step, speed_mps, math.pi * speed_mps / step, nat.natural_step_period_s,
                       "step and speed given; omega_h = pi speed / step")
    speed = step * nat.omega_h_rad_s / math.pi
    src = "step given" if step_length_m is not None else f"step = {STEP_PER_LEG:.3f} x leg length (x_sym)"
    return Targets(step, speed, nat.omega_h_rad_s, nat.natural_step_period_s,
                   f"{src}; natural frequency; speed = step omega_h / pi")


# --- worker jobs (module level: they run in a fork pool) ----------------------------------------

def _optimise_job(job: dict[str, Any]) -> dict[str, Any]:
    robot = load_robot(job["robot"])
    problem = PatternProblem(**job["problem"])
    run = optimise_pattern(robot, problem, job["optimizer"], job["pop_size"], job["generations"], job["seed"])
    record = pattern_record(run, problem, "pattern", robot.name, job["terrain"],
                            f"tfs fit (GAOFSF {problem.objective}, {job['optimizer']}, seed {job['seed']})",
                            job["command"])
    return record


def _episode_job(job: dict[str, Any]) -> dict[str, Any]:
    """One ``tfs walk`` (in-process, supervisor on), summarised from the per-tick values its bag
    would hold (``walk_once`` with no bag: the verdict a user gets from the same command, a third
    of the wall time), and its screening score."""
    from tfs_controller.cli.walk_cmd import walk_once

    summary = walk_once(job["robot_file"], job["terrain"], job["pattern_file"], job["v0"], job["duration"], [],
                        0, None)
    duration = job["duration"]
    row = {"v0_mps": job["v0"], **{k: summary[k] for k in BASIN_KEYS}}
    alive = min((summary["fall_time_s"] if summary["fell"] else summary["sim_time_s"]) / duration, 1.0)
    expected = duration / job["step_period_s"]
    walked = not summary["fell"] and summary["steps"] >= 0.7 * expected and summary["distance_m"] > 0.0
    cycle = walked and summary["limit_cycle_period_steps"] == 1
    on_speed = walked and abs(summary["mean_speed_mps"] / job["planned_mps"] - 1.0) <= SPEED_TOLERANCE
    row["score"] = alive + float(walked) + float(cycle) + float(on_speed)
    return row


def _pool_map(fn: Callable[[dict[str, Any]], dict[str, Any]], jobs: Sequence[dict[str, Any]], cfg: FitConfig,
              tick: Callable[[], None]) -> list[dict[str, Any]]:
    """Jobs in order, on the episode runner (``cfg.backend``, ``cfg.workers``)."""
    return run_batch(fn, jobs, cfg.backend, cfg.workers, cfg.address, lambda _i, _r: tick())


def planned_speed(record: dict[str, Any], robot: RobotSpec) -> float:
    """The plan's own step length times omega_h / pi (m/s)."""
    pf = pattern_from_dict(record, "fit candidate")
    plan = plan_step(pf.pattern.chromosome, pf.pattern.omega_h_rad_s, robot, pf.slope_rad)
    length = float(plan.step_length_m[0]) if np.isfinite(plan.step_length_m[0]) else float(
        record["target_step_length_m"])
    return length * pf.pattern.omega_h_rad_s / math.pi


def good_walk(row: dict[str, Any], planned_mps: float) -> bool:
    """No fall, a one-step limit cycle, mean speed within SPEED_TOLERANCE of the plan."""
    return (not row["fell"] and row["limit_cycle_period_steps"] == 1
            and abs(row["mean_speed_mps"] / planned_mps - 1.0) <= SPEED_TOLERANCE)


def _runs(rows: list[dict[str, Any]], ok: Callable[[dict[str, Any]], bool]) -> list[list[float]]:
    """Contiguous runs of grid v0 for which ``ok`` holds, in v0 order."""
    runs: list[list[float]] = []
    current: list[float] = []
    for r in sorted(rows, key=lambda r: r["v0_mps"]):
        if ok(r):
            current.append(r["v0_mps"])
        elif current:
            runs.append(current)
            current = []
    if current:
        runs.append(current)
    return runs


def screen_promises_v0(cand: Candidate) -> bool:
    """At least ``MIN_GOOD_SCREEN`` of the candidate's screening walks are good (``good_walk``):
    else its 30 s basin cannot hold a good run ``2 V0_MARGIN_MPS`` wide, and the fit goes
    straight to the gain search."""
    return sum(good_walk(r, cand.planned_speed_mps) for r in cand.screen) >= MIN_GOOD_SCREEN


def choose_v0(rows: list[dict[str, Any]], planned_mps: float) -> tuple[list[float] | None, float | None]:
    """(converging [lo, hi], v0 in the middle of the widest good run) from basin rows."""
    converging = max(_runs(rows, lambda r: not r["fell"] and r["limit_cycle_period_steps"] == 1),
                     key=len, default=[])
    good = max(_runs(rows, lambda r: good_walk(r, planned_mps)), key=len, default=[])
    rng = [converging[0], converging[-1]] if converging else None
    if not good or good[-1] - good[0] < 2 * V0_MARGIN_MPS - 1e-9:
        return rng, None
    mid = 0.5 * (good[0] + good[-1])
    return rng, round(round(mid / V0_STEP_MPS) * V0_STEP_MPS, 6)


def screen_rank(cand: Candidate) -> tuple[int, float, float]:
    """Screening order: the fewest falls, then the screening score, then the pattern's fitness."""
    return sum(not r["fell"] for r in cand.screen), cand.screen_score, float(cand.record["fitness"])


def basin_rank(cand: Candidate, rows: list[dict[str, Any]]) -> tuple[bool, float, tuple[int, float, float]]:
    """Basin order: a v0 with its margin (``choose_v0``), then the widest converging range of v0
    (a pattern whose first step fails from some v0 inside its range has a narrower one), then
    ``screen_rank``."""
    converging, v0 = choose_v0(rows, cand.planned_speed_mps)
    width = round(converging[1] - converging[0], 6) if converging else -1.0
    return v0 is not None, width, screen_rank(cand)


def v0_grid(planned_mps: float) -> list[float]:
    lo = max(V0_STEP_MPS, round(V0_GRID_FACTORS[0] * planned_mps / V0_STEP_MPS) * V0_STEP_MPS)
    hi = round(V0_GRID_FACTORS[1] * planned_mps / V0_STEP_MPS) * V0_STEP_MPS
    n = round((hi - lo) / V0_STEP_MPS) + 1
    return [round(lo + i * V0_STEP_MPS, 6) for i in range(n)]


def _no_progress(stage: str, total: int) -> Callable[[], None]:
    return lambda: None


class Fitter:
    """The four stages of the module docstring on one robot file."""

    def __init__(self, robot_path: str, cfg: FitConfig, progress: Progress = _no_progress,
                 log: Callable[[str], None] = lambda _: None) -> None:
        self.robot_path = robot_path
        self.robot = load_robot(robot_path)
        self.cfg = cfg
        self.progress = progress
        self.log = log
        self.slope = parse_terrain(cfg.terrain).slope_at(0.0)
        self.work = Path(".")  # set by run()

    def candidates(self, targets: Targets) -> list[Candidate]:
        cfg = self.cfg
        problem = {"objective": cfg.objective, "step_length_m": targets.step_length_m,
                   "speed_m_s": targets.speed_mps, "omega_h_rad_s": targets.omega_h_rad_s,
                   "slope_rad": self.slope}
        seeds = [cfg.seed * 100 + k for k in range(cfg.candidates)]
        jobs = [{"robot": self.robot_path, "problem": problem, "optimizer": cfg.optimizer, "seed": s,
                 "pop_size": cfg.pop_size, "generations": cfg.generations, "terrain": cfg.terrain,
                 "command": self.command()} for s in seeds]
        records = _pool_map(_optimise_job, jobs, cfg, self.progress("pattern", len(jobs)))
        return [Candidate(s, r, planned_speed(r, self.robot)) for s, r in zip(seeds, records, strict=True)]

    def command(self) -> str:
        c = self.cfg
        parts = [f"tfs fit {self.robot_path} --terrain {c.terrain} --seed {c.seed} --optimizer {c.optimizer}"]
        if c.step_length_m is not None:
            parts.append(f"--step-length {c.step_length_m}")
        if c.speed_mps is not None:
            parts.append(f"--speed {c.speed_mps}")
        return " ".join(parts)

    def _robot_file(self, gains: WalkingGains, source: str) -> str:
        path = self.work / f"robot_{source}.yaml"
        path.write_text(yaml.safe_dump(robot_file_with_gains(self.robot_path, gains, source), sort_keys=False),
                        encoding="utf-8")
        return str(path)

    def _pattern_file(self, cand: Candidate) -> str:
        path = self.work / f"candidate_{cand.seed}.yaml"
        if not path.exists():
            save_pattern(path, cand.record)
        return str(path)

    def _walk_jobs(self, cand: Candidate, robot_file: str, v0s: Sequence[float], duration: float) -> list[dict]:
        return [{"robot_file": robot_file, "pattern_file": self._pattern_file(cand), "terrain": self.cfg.terrain,
                 "v0": v, "duration": duration, "planned_mps": cand.planned_speed_mps,
                 "step_period_s": cand.pattern.step_period_s} for v in v0s]

    def screen(self, cands: list[Candidate], robot_file: str) -> None:
        n = len(SCREEN_V0_FACTORS)
        jobs = [j for c in cands for j in self._walk_jobs(c, robot_file, [round(f * c.planned_speed_mps, 3)
                                                                          for f in SCREEN_V0_FACTORS],
                                                          self.cfg.screen_duration_s)]
        rows = _pool_map(_episode_job, jobs, self.cfg, self.progress("screen", len(jobs)))
        for i, c in enumerate(cands):
            c.screen = rows[i * n:(i + 1) * n]
            c.screen_score = float(sum(r["score"] for r in c.screen))

    def basins(self, cands: list[Candidate], robot_file: str) -> list[list[dict[str, Any]]]:
        """The v0 grid walked for each candidate (one pool, one progress bar)."""
        jobs = [self._walk_jobs(c, robot_file, v0_grid(c.planned_speed_mps), self.cfg.walk_duration_s) for c in cands]
        rows = _pool_map(_episode_job, [j for js in jobs for j in js], self.cfg,
                         self.progress("basin", sum(map(len, jobs))))
        out, start = [], 0
        for js in jobs:
            out.append(rows[start:start + len(js)])
            start += len(js)
        return out

    def search_gains(self, cand: Candidate) -> WalkingGains:
        from tfs_controller.gain_search import search

        v0s = tuple(round(f * cand.planned_speed_mps, 3) for f in SCREEN_V0_FACTORS)
        coefficients, score, _ = search(self.robot_path, ((self._pattern_file(cand), self.cfg.terrain, v0s),),
                                        self.cfg.walk_duration_s, self.cfg.seed, 40, 4, self.cfg.gain_budget_s,
                                        self.cfg.workers, strict=True, planned_mps=(cand.planned_speed_mps,),
                                        backend=self.cfg.backend, address=self.cfg.address)
        self.log(f"gain search: score {score:.2f} of {4 * len(v0s)}")
        return derive_gains(self.robot, coefficients)

    def _settle(self, report: FitReport, cands: list[Candidate], gains: WalkingGains, source: str,
                basin_if: Callable[[Candidate], bool] = lambda _: True) -> None:
        """Screen the candidates with these gains; when ``basin_if`` says the screening leaves the
        best-screened one a chance, walk the v0 basins of the ``BASIN_CONTENDERS`` best and keep
        the one ``basin_rank`` puts first (a v0 with its margin, then the widest converging range)."""
        robot_file = self._robot_file(gains, source)
        self.screen(cands, robot_file)
        ranked = sorted(cands, key=screen_rank, reverse=True)
        best = ranked[0]
        report.chosen, report.gains, report.gain_source = best, gains, source
        if not basin_if(best):
            report.ok, report.basin, report.converging_v0_mps, report.v0_mps = False, [], None, None
            report.reason = (f"{sum(good_walk(r, best.planned_speed_mps) for r in best.screen)} of "
                             f"{len(best.screen)} screening walks reach a one-step cycle within "
                             f"{SPEED_TOLERANCE:.0%} of the planned speed (needs {MIN_GOOD_SCREEN})")
            return
        contenders = [best, *(c for c in ranked[1:] if screen_promises_v0(c))][:BASIN_CONTENDERS]
        basins = self.basins(contenders, robot_file)
        for c, rows in zip(contenders, basins, strict=True):
            converging, v0 = choose_v0(rows, c.planned_speed_mps)
            self.log(f"basin of candidate seed {c.seed} ({source} gains): converging v0 {converging}, v0 {v0}")
        pick = max(range(len(contenders)), key=lambda i: basin_rank(contenders[i], basins[i]))
        report.chosen = best = contenders[pick]
        report.basin = basins[pick]
        report.converging_v0_mps, report.v0_mps = choose_v0(report.basin, best.planned_speed_mps)
        report.ok = report.v0_mps is not None
        good = [r["v0_mps"] for r in report.basin if good_walk(r, best.planned_speed_mps)]
        report.reason = "" if report.ok else (
            f"no run of v0 {2 * V0_MARGIN_MPS:.2f} m/s wide walks to a one-step cycle within "
            f"{SPEED_TOLERANCE:.0%} of the planned {best.planned_speed_mps:.3f} m/s (good v0: {good or 'none'})")

    def run(self, out_dir: Path) -> FitReport:
        start = time.perf_counter()
        self.work = out_dir / "fit_work"
        self.work.mkdir(parents=True, exist_ok=True)
        targets = targets_for(self.robot, self.cfg.step_length_m, self.cfg.speed_mps)
        self.log(f"targets: step {targets.step_length_m:.3f} m, {targets.speed_mps:.3f} m/s, omega_h "
                 f"{targets.omega_h_rad_s:.3f} rad/s ({targets.source})")
        cands = self.candidates(targets)
        report = FitReport(self.robot.name, False, targets, cands, None, "rule", gains_for_robot(self.robot))
        self._settle(report, cands, report.gains, "rule", screen_promises_v0)
        if not report.ok:
            assert report.chosen is not None
            self.log(f"rule gains: {report.reason}; searching gains on candidate seed {report.chosen.seed}")
            self._settle(report, cands, self.search_gains(report.chosen), "search")
        report.wall_time_s = time.perf_counter() - start
        return report


def robot_file_with_gains(robot_path: str, gains: WalkingGains, source: str) -> dict[str, Any]:
    """The input robot file's mapping with the fitted ``gains:`` and ``gains_source``."""
    from mujoco_bridge.core.data_file import read_named_yaml
    from mujoco_bridge.core.robot import ROBOTS_DIR

    data, _ = read_named_yaml(robot_path, ROBOTS_DIR, "robot")
    out = dict(data)
    out["gains"] = {k: round(v, 6) for k, v in gains.to_dict().items()}
    out["gains_source"] = source
    return out

"""Posture genes (c_h, c_k) of a pattern for a slope, searched in simulation (thesis 5.3).

The thesis adapts a basic pattern to other slopes by its two posture genes
only, hip offset ``c_h`` and knee lock angle ``c_k``, the other genes fixed
and the step-length constraint released (5.3: "tuning c_h and c_k while
keeping the values of (A_i, B_i, C_i, t1, t2) fixed"). It found them with the
GA on the planned motion. Here the planned motion is not enough on
up-slopes: every plan the GAOFSF finds for +10 degrees touches down with the
CG 0.15 m behind the stance ankle and asks the stance leg to lift the body
0.05 m in a step, which the soft stance controller (eq 4.3, only the foot's
ankle torque acts on the whole body) does not do; the robot rolls back within
3 s. So the posture genes are judged by what matters, walking episodes:

- a grid over (c_h, c_k); each cell walks from every initial speed in
  ``v0s`` for ``duration_s`` on the slope (in-process episodes, deterministic);
- a cell *walks* when no episode falls and every episode still steps forward
  (its last steps longer than ``MIN_STEP_M``); with ``require_cycle`` (``tfs posture
  --converged``) every episode must also have settled into a limit cycle (the sweeps'
  stability test, ``gait_summary.limit_cycle_period``);
- the chosen cell walks and so do its grid neighbours (a margin for a slope
  estimate that is off); of those, the ones whose mean speed is within
  ``SPEED_TOLERANCE_MPS`` of the best match to the target speed (the
  pattern's) are kept, and of these the one nearest to a reference posture
  (distance in the (c_h, c_k) plane) is chosen: the pattern's own, planned
  (c_h, c_k) for ``tfs posture`` (the smallest change of what the optimiser
  planned), the previous slope's choice for ``tfs sweep slope`` (a path
  through the walking region from the flat pattern's posture on, so the
  samples move smoothly with the slope and the cubics of eqs 5.16-5.17 fit
  them). With no robust cell, the same order over every walking cell; none
  walks: None.
- a step-length target (``min_step_m``, ``tfs posture --min-step-length``) takes the
  place of the speed match: only the walking cells whose steps are at least that long
  count, robust ones first, nearest the reference posture; none: None. The step-length
  scale R (``step_scale``, R_I = R_II, thesis 5.2) and the stride frequency (``omega_h``,
  t1 and t2 following as fractions of Ts, thesis 5.1) apply to every cell: the thesis
  changes gaits by these parameters of its basic pattern and postures them by c_h, c_k.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.progress import Progress
from mujoco_bridge.runner import WORKERS, run_batch
from tfs_controller.episode import run_episode
from tfs_controller.gait_summary import limit_cycle_period
from tfs_pattern_gen.core.pattern_file import load_pattern

MIN_STEP_M = 0.05  # a walking cell must still step forward (the sweeps' test)
SPEED_TOLERANCE_MPS = 0.03  # cells this close to the best speed match count as equally good


@dataclass(frozen=True)
class PostureGrid:
    """The (c_h, c_k) values tried, rad."""

    c_h: tuple[float, ...]
    c_k: tuple[float, ...]

    @classmethod
    def spanning(cls, c_h: tuple[float, float, float], c_k: tuple[float, float, float]) -> PostureGrid:
        """From (first, last, step) for each gene, ends included."""
        def values(first: float, last: float, step: float) -> tuple[float, ...]:
            if step <= 0 or last < first:
                raise ValueError(f"grid ({first}, {last}, {step}): need first <= last and step > 0")
            n = round((last - first) / step) + 1
            return tuple(round(first + i * step, 6) for i in range(n))
        return cls(values(*c_h), values(*c_k))


@dataclass
class Cell:
    """One (c_h, c_k) walked from every v0."""

    c_h: float
    c_k: float
    walks: bool
    mean_speed_mps: float  # over the v0s, distance / time (a fall counts what it walked)
    fall_times_s: list[float | None] = field(default_factory=list)  # per v0
    steps: list[int] = field(default_factory=list)  # touch-downs per v0
    step_length_m: float | None = None  # median of the last steps, over the v0s
    cycles: list[int | None] = field(default_factory=list)  # limit-cycle period in steps per v0 (None: none)


@dataclass
class PostureResult:
    slope_deg: float
    chosen: Cell | None
    robust: bool  # the chosen cell's neighbours walk too
    cells: list[Cell]

    def as_dict(self) -> dict[str, Any]:
        return {"slope_deg": self.slope_deg, "robust": self.robust,
                "chosen": None if self.chosen is None else asdict(self.chosen),
                "cells": [asdict(c) for c in self.cells]}


def _episode(job: dict[str, Any]) -> dict[str, Any]:
    pf = load_pattern(job["pattern"])
    changes = {"c_h": job["c_h"], "c_k": job["c_k"]}
    if job.get("step_scale") is not None:
        changes.update(R_I=job["step_scale"], R_II=job["step_scale"])
    if job.get("omega_h") is not None:
        changes.update(omega_h_rad_s=job["omega_h"])
    pattern = pf.pattern.with_changes(**changes)
    res = run_episode(load_robot(job["robot"]), parse_terrain(job["terrain"]), pattern, job["v0"],
                      job["duration_s"], slope_rad=job["slope_rad"])
    last = res.touchdown_step_lengths_m[-4:]
    forward = bool(last) and min(last) > MIN_STEP_M
    cycle = None if res.fell else limit_cycle_period(res.touchdown_speeds_mps)
    return {"fell": res.fell, "fall_time_s": res.fall_time_s, "forward": forward, "steps": res.touchdowns,
            "cycle": cycle,
            "speed": res.distance_m / res.sim_time_s if res.sim_time_s > 0 else 0.0,
            "step_length_m": float(np.median(last)) if last else None}


def evaluate_grid(robot: str, pattern: str, terrain: str, slope_rad: float, grid: PostureGrid,
                  v0s: Sequence[float], duration_s: float, workers: int = WORKERS, backend: str = "local",
                  address: str | None = None, step_scale: float | None = None,
                  omega_h: float | None = None, require_cycle: bool = False) -> list[Cell]:
    """Every cell of the grid walked from every v0 (episodes on the runner: ``workers`` local
    processes or Ray), with progress: episodes done, time left, cells that walk so far.
    ``step_scale``: R_I = R_II in every cell, ``omega_h``: its stride frequency (rad/s); None:
    the pattern file's. ``require_cycle``: a cell walks only when every walk settled into a limit cycle."""
    cells = [(ch, ck) for ch in grid.c_h for ck in grid.c_k]
    jobs = [dict(robot=robot, pattern=pattern, terrain=terrain, slope_rad=slope_rad, c_h=ch, c_k=ck, v0=v,
                 duration_s=duration_s, step_scale=step_scale, omega_h=omega_h)
            for ch, ck in cells for v in v0s]
    n = len(v0s)

    def walked(r: dict[str, Any] | None) -> bool:
        return r is not None and not r["fell"] and r["forward"] and (not require_cycle or r["cycle"] is not None)

    done: dict[int, dict[str, Any]] = {}
    walking = 0
    with Progress(len(jobs), f"posture {terrain}") as bar:
        def tick(i: int, run: dict[str, Any]) -> None:
            nonlocal walking
            done[i] = run
            cell = [done.get(k) for k in range(i - i % n, i - i % n + n)]
            if all(walked(r) for r in cell):
                walking += 1
            bar.set_best(f"{walking} cells walk")
            bar.update()
        runs = run_batch(_episode, jobs, backend, workers, address, tick)
    out = []
    for i, (ch, ck) in enumerate(cells):
        mine = runs[i * n:(i + 1) * n]
        lengths = [r["step_length_m"] for r in mine if r["step_length_m"] is not None]
        out.append(Cell(ch, ck, all(walked(r) for r in mine),
                        float(np.mean([r["speed"] for r in mine])),
                        [r["fall_time_s"] for r in mine], [r["steps"] for r in mine],
                        float(np.median(lengths)) if lengths else None, [r["cycle"] for r in mine]))
    return out


def choose(cells: list[Cell], grid: PostureGrid, target_speed_mps: float,
           reference: tuple[float, float], min_step_m: float | None = None) -> tuple[Cell | None, bool]:
    """The cell to use (module docstring) and whether its neighbours walk too."""
    by_index = {(grid.c_h.index(c.c_h), grid.c_k.index(c.c_k)): c for c in cells}

    def neighbours_walk(i: int, j: int) -> bool:
        near = [by_index.get((i + di, j + dj)) for di, dj in ((-1, 0), (1, 0), (0, -1), (0, 1))]
        return all(c.walks for c in near if c is not None)

    walking = [(ij, c) for ij, c in by_index.items() if c.walks]
    if min_step_m is not None:
        walking = [(ij, c) for ij, c in walking if c.step_length_m is not None and c.step_length_m >= min_step_m]
    if not walking:
        return None, False
    robust = [c for ij, c in walking if neighbours_walk(*ij)]
    pool = robust or [c for _, c in walking]
    if min_step_m is None:
        match = min(abs(c.mean_speed_mps - target_speed_mps) for c in pool)
        pool = [c for c in pool if abs(c.mean_speed_mps - target_speed_mps) <= match + SPEED_TOLERANCE_MPS]
    # Nearest to the reference posture (distances equal to 1e-6 rad tie), then the target speed.
    best = min(pool, key=lambda c: (round(math.hypot(c.c_h - reference[0], c.c_k - reference[1]), 6),
                                    abs(c.mean_speed_mps - target_speed_mps), -min(c.steps)))
    return best, bool(robust)


def search_posture(robot: str, pattern: str, slope_deg: float, grid: PostureGrid, v0s: Sequence[float],
                   duration_s: float, target_speed_mps: float, reference: tuple[float, float],
                   workers: int = WORKERS, backend: str = "local", address: str | None = None,
                   step_scale: float | None = None, min_step_m: float | None = None,
                   omega_h: float | None = None, require_cycle: bool = False) -> PostureResult:
    """(c_h, c_k) for ``pattern`` on a constant ``slope_deg`` terrain (module docstring)."""
    terrain = "flat" if slope_deg == 0 else f"slope:{slope_deg:g}"
    cells = evaluate_grid(robot, pattern, terrain, float(np.radians(slope_deg)), grid, v0s, duration_s, workers,
                          backend, address, step_scale, omega_h, require_cycle)
    chosen, robust = choose(cells, grid, target_speed_mps, reference, min_step_m)
    return PostureResult(slope_deg, chosen, robust, cells)

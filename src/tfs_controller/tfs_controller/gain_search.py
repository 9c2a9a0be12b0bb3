"""Search the gain rule's coefficients in simulation: ``python -m tfs_controller.gain_search``.

Cases: ``--case PATTERN@TERRAIN@V0,V0,...`` (repeatable) scores a set of
(pattern, terrain, initial speeds) at once, so one rule serves several
patterns and slopes; without ``--case``: ``--pattern`` on ``--terrain`` at ``--v0``.

What it optimises: the coefficients of ``core.gains`` (dimensionless; the
rule turns them into N m/rad for any robot), so a result carries over to
robots it never saw. Score of a coefficient set: over initial speeds
``--v0`` (the thesis's basin 0.5-1.35 m/s), each episode of ``--duration``
seconds earns its surviving fraction of the time, plus 1 if it walked to the
end with steps of about the pattern's period, plus 1 if its last four
touch-down speeds agree within 5 % (converged), and, when the case names its planned speed
(``tfs fit``), plus 1 if the mean speed is within ``SPEED_TOLERANCE`` of it: the thesis tunes
the gains "so that the step ends at the planned CG magnitude" (4.1), and a gait that converges
at half its planned speed has not. The sum is the score; widening the range of converging
initial speeds is what raises it.

Method: a (1 + lambda) evolution strategy in log-coefficient space (each
coefficient bounded to a factor ``BOUND`` around the rule's default), the
step size shrinking on failure; the first generation samples the whole box.
Deterministic for a seed and a number of generations: candidates come from
``numpy.random.default_rng(seed)`` in the parent process and the episode
runner (mujoco_bridge.runner, local or ``--backend ray``) keeps their order.
``--budget-s`` only stops it early (at a generation boundary), as does a
perfect score. At most 2 worker processes (the machine is shared).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.progress import Progress
from mujoco_bridge.runner import Runner, add_runner_options
from tfs_controller.core.gains import COEFFICIENT_NAMES, DEFAULT_COEFFICIENTS, RULE_FILE, derive_gains
from tfs_controller.episode import run_episode
from tfs_controller.gait_summary import CYCLE_TOLERANCE, LAST_STEPS
from tfs_pattern_gen.core.pattern_file import load_pattern

BOUND = 10.0  # each coefficient searched within [default / BOUND, default * BOUND]
SPEED_TOLERANCE = 0.3  # mean speed within 30 % of the case's planned speed

_CTX: dict[str, object] = {}


Case = tuple[str, str, tuple[float, ...]]  # (pattern, terrain, initial speeds)


def parse_case(text: str) -> Case:
    """``PATTERN@TERRAIN@V0,V0,...`` -> (pattern, terrain, v0s)."""
    try:
        pattern, terrain, v0s = text.split("@")
        return pattern, terrain, tuple(float(v) for v in v0s.split(","))
    except ValueError as err:
        raise argparse.ArgumentTypeError(f"case {text!r}: expected PATTERN@TERRAIN@V0[,V0...]") from err


def _init(robot: str, cases: tuple[Case, ...], duration: float, strict: bool = False,
          planned_mps: tuple[float | None, ...] | None = None) -> None:
    loaded = []
    for i, (pattern, terrain, v0s) in enumerate(cases):
        pf = load_pattern(pattern)
        planned = planned_mps[i] if planned_mps is not None else None
        loaded.append((pf.pattern, parse_terrain(terrain), pf.slope_rad, v0s, planned))
    _CTX.update(robot=load_robot(robot), cases=loaded, duration=duration, strict=strict)


def cycle_margin(speeds: list[float]) -> float:
    """1 when the last ``LAST_STEPS`` touch-down speeds lie within half the walk summary's cycle
    tolerance of their mean, falling linearly to 0 at 1.5 times it (0.5: just the summary's
    one-step cycle). A gait that only just meets the tolerance at the searched speeds misses it
    at speeds in between: step-to-step scatter of 3 % is noise around a cycle, not convergence."""
    v = np.asarray(speeds[-LAST_STEPS:], dtype=float)
    if v.size < LAST_STEPS or v.mean() <= 0.0:
        return 0.0
    spread = float(np.max(np.abs(v - v.mean())) / v.mean())
    return float(np.clip((1.5 * CYCLE_TOLERANCE - spread) / CYCLE_TOLERANCE, 0.0, 1.0))


def episode_score(res, pattern, duration: float, strict: bool = False,  # type: ignore[no-untyped-def]
                  planned_mps: float | None = None) -> float:
    """Surviving fraction, +1 walked forward with steps of about the period, +1 converged: the last
    four touch-down speeds within 5 %, or with ``strict`` up to 1 for the walk summary's one-step
    limit cycle with a margin (``cycle_margin``); with ``planned_mps``, +1 for a mean speed within
    ``SPEED_TOLERANCE`` of it."""
    total = min(res.sim_time_s / duration, 1.0)
    expected = duration / pattern.step_period_s
    if not res.fell and res.touchdowns >= 0.7 * expected and res.distance_m > 0.0:
        total += 1.0
        mean_mps = res.distance_m / max(res.sim_time_s, 1e-9)
        if planned_mps is not None and abs(mean_mps / planned_mps - 1.0) <= SPEED_TOLERANCE:
            total += 1.0
        last = np.asarray(res.touchdown_speeds_mps[-4:])
        if strict:
            total += cycle_margin(res.touchdown_speeds_mps)
        elif last.size == 4 and np.all(last > 0) and np.ptp(last) < 0.05 * last.mean():
            total += 1.0
    return total


def score(coefficients: dict[str, float]) -> float:
    """Score of one coefficient set in the worker's context (module docstring)."""
    robot = _CTX["robot"]
    gains = derive_gains(robot, coefficients)  # type: ignore[arg-type]
    duration = float(_CTX["duration"])  # type: ignore[arg-type]
    total = 0.0
    for pattern, terrain, slope, v0s, planned in _CTX["cases"]:  # type: ignore[attr-defined]
        for v0 in v0s:
            res = run_episode(robot, terrain, pattern, v0, duration, gains=gains,  # type: ignore[arg-type]
                              slope_rad=slope)
            total += episode_score(res, pattern, duration, bool(_CTX.get("strict", False)), planned)
    return total


def search(
    robot: str, cases: tuple[Case, ...], duration: float,
    seed: int, generations: int, population: int, budget_s: float, workers: int = 2, strict: bool = False,
    planned_mps: tuple[float | None, ...] | None = None, backend: str = "local", address: str | None = None,
) -> tuple[dict[str, float], float, list[float]]:
    """The best coefficients, their score and the best score per generation (module docstring).
    ``planned_mps``: each case's planned speed (None: no speed term)."""
    per_episode = [3 + (planned_mps is not None and planned_mps[i] is not None) for i in range(len(cases))]
    max_score = sum(n * len(c[2]) for n, c in zip(per_episode, cases, strict=True))
    rng = np.random.default_rng(seed)
    base = np.log(np.array([DEFAULT_COEFFICIENTS[k] for k in COEFFICIENT_NAMES]))
    lo, hi = base - math.log(BOUND), base + math.log(BOUND)

    def as_dict(x: np.ndarray) -> dict[str, float]:
        return {k: float(round(math.exp(v), 4)) for k, v in zip(COEFFICIENT_NAMES, x, strict=True)}

    best_x, best_s, history = base.copy(), -1.0, []
    sigma = 0.5
    start = time.monotonic()
    with Runner(
        backend, min(workers, 2), address, initializer=_init, initargs=(robot, cases, duration, strict, planned_mps)
    ) as pool, Progress(generations * population, "gain search", "candidate") as bar:
        for gen in range(generations):
            if gen == 0:
                cands = [base] + [rng.uniform(lo, hi) for _ in range(population - 1)]
            else:
                cands = [np.clip(best_x + sigma * rng.standard_normal(base.size), lo, hi)
                         for _ in range(population)]
            scores = pool.map(score, [as_dict(c) for c in cands], lambda _i, _s: bar.update())
            i = int(np.argmax(scores))
            if scores[i] > best_s:
                best_x, best_s = cands[i], scores[i]
                sigma = min(sigma * 1.2, 1.0)
            else:
                sigma = max(sigma * 0.8, 0.05)
            history.append(best_s)
            bar.set_best(f"best {best_s:.2f} of {max_score}")
            bar.write(f"gen {gen}: best {best_s:.3f} (this gen {max(scores):.3f}), sigma {sigma:.2f}")
            if best_s >= max_score - 1e-6:
                bar.write("every initial speed converged: stopping")
                break
            if time.monotonic() - start > budget_s:
                bar.write(f"budget of {budget_s:.0f} s spent after generation {gen}")
                break
    return as_dict(best_x), best_s, history


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tfs_controller.gain_search", description=__doc__.split("\n")[0])
    p.add_argument("--robot", default="nusbip")
    p.add_argument("--terrain", default="flat")
    p.add_argument("--pattern", default="x_sym")
    p.add_argument("--v0", type=float, nargs="+", default=[0.5, 0.8, 1.1, 1.35])
    p.add_argument("--case", type=parse_case, action="append", default=None,
                   help="PATTERN@TERRAIN@V0,V0,... (repeatable; replaces --pattern/--terrain/--v0)")
    p.add_argument("--duration", type=float, default=8.0, help="seconds per episode")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--generations", type=int, default=40)
    p.add_argument("--population", type=int, default=4)
    p.add_argument("--budget-s", type=float, default=600.0, help="stop after this wall time (s)")
    p.add_argument("--workers", type=int, default=2)
    add_runner_options(p)
    p.add_argument("--out", type=Path, help="write the best coefficients here (YAML)")
    p.add_argument("--write-rule", action="store_true", help=f"overwrite the shipped rule file {RULE_FILE.name}")
    a = p.parse_args(argv)
    cases = tuple(a.case) if a.case else ((a.pattern, a.terrain, tuple(a.v0)),)
    best, best_score, history = search(a.robot, cases, a.duration, a.seed,
                                       a.generations, a.population, a.budget_s, a.workers,
                                       backend=a.backend, address=a.address)
    doc = {
        "coefficients": best,
        "search": {"score": best_score, "max_score": 3 * sum(len(c[2]) for c in cases), "robot": a.robot,
                   "cases": [f"{p}@{t}@{','.join(str(v) for v in vs)}" for p, t, vs in cases],
                   "duration_s": a.duration, "seed": a.seed, "generations_run": len(history)},
    }
    text = yaml.safe_dump(doc, sort_keys=False)
    print(text)
    for path in [a.out] if a.out else []:
        path.write_text(text, encoding="utf-8")
    if a.write_rule:
        RULE_FILE.write_text("# Written by python -m tfs_controller.gain_search; dimensionless (see core/gains.py).\n"
                             + text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

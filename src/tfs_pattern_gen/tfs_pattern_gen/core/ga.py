"""Real-valued GA of the GAOFSF method (thesis section 3.3.1, eqs 3.28-3.37).

Operators act on one or two individuals (1-D arrays) with per-gene bounds
``a`` (lower) and ``b`` (upper). Printed typos fixed (noted at each operator):
eq 3.29 gives ``a_i`` twice (the second is ``b_i``); eq 3.30 writes
``x_i - (x_i + a_i) f(G)`` for the step toward the lower bound, which is
``x_i - (x_i - a_i) f(G)`` (Michalewicz's operator: it stays inside [a, b]).

One generation (the thesis's steps 3-5, GAOT-style as the thesis's operator
set is GAOT's): probabilistic selection of a new population (fitness-
proportional by default, as the thesis states after eq 3.27; ranking
selectable), then each operator of the objective's table applied a fixed
number of times to randomly drawn members (the children replace them), one
vectorised evaluation, then the previous generation's best ``elitism``
members replace the worst as many (elitism). All randomness comes from
the one ``numpy.random.Generator``: a seed gives the same run.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray

Array = NDArray[np.float64]
Rng = np.random.Generator


# --- mutation -----------------------------------------------------------------------------------

def _pick_gene(a: Array, b: Array, rng: Rng) -> int:
    """A random variable j among the free genes (a_j < b_j); a fixed gene (e.g. c_k = 0 in op1) is no variable."""
    free = np.flatnonzero(b > a)
    return int(free[rng.integers(free.size)]) if free.size else int(rng.integers(a.size))


def uniform_mutation(x: Array, a: Array, b: Array, rng: Rng) -> Array:
    """eq 3.28: one random gene j set to U(a_j, b_j)."""
    y = x.copy()
    j = _pick_gene(a, b, rng)
    y[j] = rng.uniform(a[j], b[j])
    return y


def boundary_mutation(x: Array, a: Array, b: Array, rng: Rng) -> Array:
    """eq 3.29: one random gene j set to a_j (r < 0.5) or b_j (r >= 0.5)."""
    y = x.copy()
    j = _pick_gene(a, b, rng)
    y[j] = a[j] if rng.uniform() < 0.5 else b[j]
    return y


def nonuniform_delta(g: int, g_max: int, shape_b: float, r2: float) -> float:
    """f(G) = (r2 (1 - G / G_max))^b of eq 3.30."""
    return float((r2 * (1.0 - g / g_max)) ** shape_b)


def _nonuniform_gene(xj: float, aj: float, bj: float, g: int, g_max: int, shape_b: float, rng: Rng) -> float:
    r1, r2 = rng.uniform(), rng.uniform()
    f = nonuniform_delta(g, g_max, shape_b, r2)
    if r1 < 0.5:
        return xj + (bj - xj) * f
    return xj - (xj - aj) * f  # eq 3.30, printed "(x_i + a_i)" read as (x_i - a_i)


def nonuniform_mutation(
    x: Array, a: Array, b: Array, rng: Rng, g: int, g_max: int, shape_b: float = 3.0
) -> Array:
    """eq 3.30: one random gene moved toward a bound by a step shrinking as G -> G_max."""
    y = x.copy()
    j = _pick_gene(a, b, rng)
    y[j] = _nonuniform_gene(x[j], a[j], b[j], g, g_max, shape_b, rng)
    return y


def multi_nonuniform_mutation(
    x: Array, a: Array, b: Array, rng: Rng, g: int, g_max: int, shape_b: float = 3.0
) -> Array:
    """Non-uniform mutation applied to every gene (section 3.3.1)."""
    return np.array([_nonuniform_gene(x[j], a[j], b[j], g, g_max, shape_b, rng) for j in range(x.size)])


# --- crossover ----------------------------------------------------------------------------------

def simple_crossover(x: Array, y: Array, rng: Rng) -> tuple[Array, Array]:
    """eqs 3.31-3.32: swap the tails after a random cut r in 1..m (genes i >= r, 0-based r-1)."""
    r = rng.integers(1, x.size + 1)  # r in 1..m; genes i < r (1-based) kept
    cut = r - 1
    x2 = np.concatenate([x[:cut], y[cut:]])
    y2 = np.concatenate([y[:cut], x[cut:]])
    return x2, y2


def arithmetic_crossover(x: Array, y: Array, rng: Rng) -> tuple[Array, Array]:
    """eqs 3.33-3.34: X' = r X + (1 - r) Y, Y' = (1 - r) X + r Y, r = U(0, 1)."""
    r = rng.uniform()
    return r * x + (1 - r) * y, (1 - r) * x + r * y


def heuristic_crossover(
    x: Array, y: Array, fx: float, fy: float, a: Array, b: Array, rng: Rng, retries: int = 3
) -> tuple[Array, Array]:
    """eqs 3.35-3.37: X' = X + r (X - Y) from the better parent X, Y' = X.

    A new r is drawn while X' is infeasible (eq 3.37); after ``retries``
    failures the children are the parents.
    """
    if fy > fx:  # X must be the better one
        x, y = y, x
    for _ in range(retries):
        r = rng.uniform()
        child = x + r * (x - y)
        if np.all(child >= a) and np.all(child <= b):  # eq 3.37 feasibility
            return child, x.copy()
    return x.copy(), y.copy()


# --- selection ----------------------------------------------------------------------------------

def normgeom_probabilities(fitness: Array, q: float = 0.08) -> Array:
    """Normalised geometric ranking: P(rank r) = q' (1 - q)^(r - 1), q' = q / (1 - (1 - q)^N)."""
    n = fitness.size
    order = np.argsort(-fitness, kind="stable")
    qp = q / (1.0 - (1.0 - q) ** n)
    prob = np.empty(n)
    prob[order] = qp * (1.0 - q) ** np.arange(n)
    return prob / prob.sum()


def roulette_probabilities(fitness: Array) -> Array:
    """Fitness-proportional ("based on probabilities, not ranking", after eq 3.27); negatives count 0."""
    f = np.maximum(fitness, 0.0)
    total = f.sum()
    return f / total if total > 0 else np.full(f.size, 1.0 / f.size)


def select(fitness: Array, rng: Rng, method: str = "normgeom", q: float = 0.08) -> NDArray[np.int_]:
    """Indices of the new population drawn with replacement (the best may be drawn many times)."""
    if method == "normgeom":
        prob = normgeom_probabilities(fitness, q)
    elif method == "roulette":
        prob = roulette_probabilities(fitness)
    else:
        raise ValueError(f"unknown selection {method!r}")
    return rng.choice(fitness.size, size=fitness.size, p=prob)


# --- the GA -------------------------------------------------------------------------------------

@dataclass(frozen=True)
class GaConfig:
    """GA set-up (table 4.2 and config/gaofsf.yaml ``ga``)."""

    pop_size: int = 150
    generations: int = 250
    selection: str = "roulette"
    selection_q: float = 0.08
    nonuniform_b: float = 3.0
    heuristic_retries: int = 3
    elitism: int = 1
    counts_pop: int = 150  # population size the counts are given for (scaled to pop_size)
    counts: dict[str, int] = field(default_factory=lambda: {  # table 4.2's six operators
        "heuristic_crossover": 15, "simple_crossover": 10, "arithmetic_crossover": 10,
        "multi_nonuniform_mutation": 50, "uniform_mutation": 20, "boundary_mutation": 10,
    })


def ga_config_from_yaml(
    path: Path | None = None, objective_code: str = "op1", **overrides: int | str | None
) -> GaConfig:
    """GaConfig from the ``ga`` section of config/gaofsf.yaml; None overrides are ignored.

    The operator counts are the objective code's table's (``counts_op2`` for op2, else ``counts``).
    """
    path = path or Path(__file__).resolve().parent.parent / "config" / "gaofsf.yaml"
    data = dict(yaml.safe_load(path.read_text(encoding="utf-8"))["ga"])
    counts = data.pop(f"counts_{objective_code}", None) or data.get("counts", {})
    for key in [k for k in data if k.startswith("counts_") and k != "counts_pop"]:
        del data[key]
    data["counts"] = {str(k): int(v) for k, v in counts.items()}
    data.update({k: v for k, v in overrides.items() if v is not None})
    return GaConfig(**data)


@dataclass
class OptimResult:
    """Best individual and the convergence history (one row per generation, 0 = initial)."""

    best_x: Array
    best_fitness: float
    history_best: list[float]
    history_mean: list[float]
    history_penalty: list[float]  # penalty of the best so far
    evaluations: int
    wall_time_s: float


class _Slots:
    """Members of the selected population handed to the operators without repetition (a random
    permutation); only when one generation's operators need more members than the population has
    does a second pass start."""

    def __init__(self, n: int, rng: Rng) -> None:
        self.n, self.rng = n, rng
        self.order = rng.permutation(n)
        self.pos = 0

    def take(self, k: int) -> NDArray[np.int_]:
        if self.pos + k > self.n:
            self.order, self.pos = self.rng.permutation(self.n), 0
        out = self.order[self.pos:self.pos + k]
        self.pos += k
        return out


def scaled_counts(cfg: GaConfig, pop_size: int) -> dict[str, int]:
    """Operator applications per generation: ``cfg.counts`` are for ``cfg.counts_pop`` members,
    scaled to ``pop_size`` (at least 1 for a listed operator)."""
    scale = pop_size / cfg.counts_pop
    return {k: max(1, round(v * scale)) if v > 0 else 0 for k, v in cfg.counts.items()}


# fitness_fn(pop (P, m)) -> (fitness (P,), penalty (P,))
FitnessFn = Callable[[Array], tuple[Array, Array]]
ProgressFn = Callable[[int, float, float, float], None]


def _better(f1: float, p1: float, f2: float, p2: float) -> bool:
    """Is (f1, p1) a better best-so-far than (f2, p2)? A constraint-free pattern beats any that
    breaks a constraint (penalty > 0), however small: eq 3.27 subtracts the penalty from the
    fitness, and a 0.01 penalty would otherwise buy a constraint violation for 0.01 of fitness."""
    if (p1 == 0.0) != (p2 == 0.0):
        return p1 == 0.0
    return f1 > f2


def _ranked(fit: Array, pen: Array) -> NDArray[np.int_]:
    """Member indices best first: penalty-free before penalised (as `_better`), then by fitness."""
    return np.lexsort((-fit, pen != 0.0))


def _best_index(fit: Array, pen: Array) -> int:
    feasible = pen == 0.0
    if feasible.any():
        return int(np.flatnonzero(feasible)[np.argmax(fit[feasible])])
    return int(np.argmax(fit))


def run_ga(
    fitness_fn: FitnessFn,
    lower: Array,
    upper: Array,
    cfg: GaConfig,
    rng: Rng,
    progress: ProgressFn | None = None,
    initial: Array | None = None,
) -> OptimResult:
    """Evolve ``cfg.generations`` generations; maximises fitness_fn (steps (1)-(8), section 3.3.1)."""
    start = time.perf_counter()
    a, b = np.asarray(lower, float), np.asarray(upper, float)
    n, m = cfg.pop_size, a.size
    pop = rng.uniform(a, b, size=(n, m))  # random initial population
    if initial is not None:  # seeded with good solutions (section 3.3.1)
        init = np.atleast_2d(initial)[:n]
        pop[: init.shape[0]] = np.clip(init, a, b)
    fit, pen = fitness_fn(pop)
    evals = n
    ib = _best_index(fit, pen)
    best_x, best_f, best_p = pop[ib].copy(), float(fit[ib]), float(pen[ib])
    hist_b, hist_m, hist_p = [best_f], [float(fit.mean())], [best_p]
    if progress:
        progress(0, best_f, hist_m[-1], best_p)
    counts = scaled_counts(cfg, n)
    for g in range(1, cfg.generations + 1):
        elite = _ranked(fit, pen)[: cfg.elitism]
        elite_x, elite_f, elite_p = pop[elite].copy(), fit[elite].copy(), pen[elite].copy()
        idx = select(fit, rng, cfg.selection, cfg.selection_q)
        pop, fit = pop[idx].copy(), fit[idx].copy()
        slots = _Slots(n, rng)
        # Heuristic crossover first: the only operator using fitness, so its parents must be
        # unchanged members of the selected population (their fitness known).
        for _ in range(counts.get("heuristic_crossover", 0)):
            i, j = slots.take(2)
            pop[i], pop[j] = heuristic_crossover(pop[i], pop[j], fit[i], fit[j], a, b, rng, cfg.heuristic_retries)
        for _ in range(counts.get("simple_crossover", 0)):
            i, j = slots.take(2)
            pop[i], pop[j] = simple_crossover(pop[i], pop[j], rng)
        for _ in range(counts.get("arithmetic_crossover", 0)):
            i, j = slots.take(2)
            pop[i], pop[j] = arithmetic_crossover(pop[i], pop[j], rng)
        for _ in range(counts.get("boundary_mutation", 0)):
            (i,) = slots.take(1)
            pop[i] = boundary_mutation(pop[i], a, b, rng)
        for _ in range(counts.get("multi_nonuniform_mutation", 0)):
            (i,) = slots.take(1)
            pop[i] = multi_nonuniform_mutation(pop[i], a, b, rng, g, cfg.generations, cfg.nonuniform_b)
        for _ in range(counts.get("nonuniform_mutation", 0)):
            (i,) = slots.take(1)
            pop[i] = nonuniform_mutation(pop[i], a, b, rng, g, cfg.generations, cfg.nonuniform_b)
        for _ in range(counts.get("uniform_mutation", 0)):
            (i,) = slots.take(1)
            pop[i] = uniform_mutation(pop[i], a, b, rng)
        fit, pen = fitness_fn(pop)
        evals += n
        # Elitism: the previous generation's best k replace this one's worst k.
        if elite.size:
            worst = _ranked(fit, pen)[n - elite.size:]
            pop[worst], fit[worst], pen[worst] = elite_x, elite_f, elite_p
        ib = _best_index(fit, pen)
        if _better(float(fit[ib]), float(pen[ib]), best_f, best_p):
            best_x, best_f, best_p = pop[ib].copy(), float(fit[ib]), float(pen[ib])
        hist_b.append(best_f)
        hist_m.append(float(fit.mean()))
        hist_p.append(best_p)
        if progress:
            progress(g, best_f, hist_m[-1], best_p)
    return OptimResult(best_x, best_f, hist_b, hist_m, hist_p, evals, time.perf_counter() - start)


def run_cmaes(
    fitness_fn: FitnessFn,
    lower: Array,
    upper: Array,
    pop_size: int,
    generations: int,
    seed: int,
    progress: ProgressFn | None = None,
    initial: Array | None = None,
) -> OptimResult:
    """Bounded CMA-ES (``cma`` package) on the same fitness, same budget (pop x gens evaluations).

    Searches in genes scaled to [0, 1] so one step size suits all genes; fixed
    genes (lower == upper) are held out.
    """
    import cma

    start = time.perf_counter()
    a, b = np.asarray(lower, float), np.asarray(upper, float)
    free = b > a
    span = np.where(free, b - a, 1.0)

    def to_x(z: Array) -> Array:
        x = np.tile(a, (z.shape[0], 1))
        x[:, free] = a[free] + z * span[free]
        return x

    z0 = np.full(int(free.sum()), 0.5) if initial is None else ((np.asarray(initial) - a) / span)[free]
    es = cma.CMAEvolutionStrategy(
        z0, 0.3,
        {"bounds": [0.0, 1.0], "popsize": pop_size, "seed": seed + 1, "verbose": -9,
         "maxiter": generations, "tolfun": 0, "tolx": 0, "tolfunhist": 0, "tolstagnation": 10**9},
    )
    best_x, best_f, best_p = a.copy(), -np.inf, np.nan
    hist_b: list[float] = []
    hist_m: list[float] = []
    hist_p: list[float] = []
    evals = 0
    for g in range(generations):
        zs = np.array(es.ask())
        xs = to_x(zs)
        fit, pen = fitness_fn(xs)
        evals += len(xs)
        es.tell(list(zs), list(-fit))
        ib = int(np.argmax(fit))
        if fit[ib] > best_f:
            best_x, best_f, best_p = xs[ib].copy(), float(fit[ib]), float(pen[ib])
        hist_b.append(best_f)
        hist_m.append(float(fit.mean()))
        hist_p.append(best_p)
        if progress:
            progress(g + 1, best_f, hist_m[-1], best_p)
    return OptimResult(best_x, best_f, hist_b, hist_m, hist_p, evals, time.perf_counter() - start)

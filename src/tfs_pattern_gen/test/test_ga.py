"""GA operators (eqs 3.28-3.37), selection, determinism, and CMA-ES on a toy fitness."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from tfs_pattern_gen.core.ga import (
    GaConfig,
    arithmetic_crossover,
    boundary_mutation,
    ga_config_from_yaml,
    heuristic_crossover,
    multi_nonuniform_mutation,
    nonuniform_delta,
    nonuniform_mutation,
    normgeom_probabilities,
    roulette_probabilities,
    run_cmaes,
    run_ga,
    scaled_counts,
    select,
    simple_crossover,
    uniform_mutation,
)

A = np.array([-1.0, 0.0, 2.0, -5.0])
B = np.array([1.0, 0.5, 3.0, 5.0])


def _x(rng):
    return rng.uniform(A, B)


def test_mutations_keep_bounds_and_change_one_gene() -> None:
    rng = np.random.default_rng(0)
    for _ in range(200):
        x = _x(rng)
        for y in (uniform_mutation(x, A, B, rng), boundary_mutation(x, A, B, rng),
                  nonuniform_mutation(x, A, B, rng, 3, 10)):
            assert np.all(y >= A) and np.all(y <= B)
            assert np.count_nonzero(y != x) <= 1
        y = multi_nonuniform_mutation(x, A, B, rng, 3, 10)
        assert np.all(y >= A) and np.all(y <= B)
        j = np.flatnonzero(boundary_mutation(x, A, B, rng) != x)
        z = boundary_mutation(x, A, B, np.random.default_rng(5))
        k = np.flatnonzero(z != x)
        assert all(z[i] in (A[i], B[i]) for i in k)
        del j


def test_nonuniform_step_shrinks_with_generations() -> None:
    g_max = 100
    steps = [nonuniform_delta(g, g_max, 3.0, 0.9) for g in range(0, g_max + 1, 10)]
    assert all(a > b for a, b in itertools.pairwise(steps))
    assert steps[-1] == 0.0
    rng = np.random.default_rng(1)
    x = (A + B) / 2
    early = np.mean([np.abs(multi_nonuniform_mutation(x, A, B, rng, 1, g_max) - x).sum() for _ in range(200)])
    late = np.mean([np.abs(multi_nonuniform_mutation(x, A, B, rng, 95, g_max) - x).sum() for _ in range(200)])
    assert late < 0.05 * early


def test_simple_crossover_swaps_tails() -> None:
    rng = np.random.default_rng(2)
    x, y = np.arange(4.0), -np.arange(1.0, 5.0)
    for _ in range(50):
        x2, y2 = simple_crossover(x, y, rng)
        assert np.array_equal(x2 + y2, x + y)  # genes only exchanged
        cut = int(np.argmax(x2 != x)) if np.any(x2 != x) else 4
        assert np.array_equal(x2[:cut], x[:cut]) and np.array_equal(x2[cut:], y[cut:])


def test_arithmetic_crossover_is_convex_combination() -> None:
    rng = np.random.default_rng(3)
    for _ in range(100):
        x, y = _x(rng), _x(rng)
        x2, y2 = arithmetic_crossover(x, y, rng)
        assert np.allclose(x2 + y2, x + y)
        lo, hi = np.minimum(x, y) - 1e-12, np.maximum(x, y) + 1e-12
        assert np.all((x2 >= lo) & (x2 <= hi)) and np.all((y2 >= lo) & (y2 <= hi))
        d = y - x
        r = (x2 - y)[0] / (x - y)[0] if d[0] != 0 else None
        if r is not None:
            assert np.allclose(x2, r * x + (1 - r) * y)


def test_heuristic_crossover_extrapolates_from_better_parent() -> None:
    rng = np.random.default_rng(4)
    for _ in range(100):
        x, y = _x(rng), _x(rng)
        c1, c2 = heuristic_crossover(x, y, fx=1.0, fy=2.0, a=A, b=B, rng=rng)  # y is better
        assert np.all(c1 >= A) and np.all(c1 <= B)
        if np.array_equal(c2, y):  # success: X' = Y + r (Y - X) with r in [0, 1)
            r = np.dot(c1 - y, y - x) / np.dot(y - x, y - x)
            assert 0.0 <= r < 1.0
            assert np.allclose(c1, y + r * (y - x))
        else:  # t failures: children are the parents
            assert {tuple(c1), tuple(c2)} == {tuple(x), tuple(y)}


def test_heuristic_crossover_gives_up_after_retries() -> None:
    x, y = np.array([0.99]), np.array([-1.0])  # any r > ~0.005 leaves [-1, 1]
    rng = np.random.default_rng(0)
    c1, c2 = heuristic_crossover(x, y, 2.0, 1.0, np.array([-1.0]), np.array([1.0]), rng, retries=0)
    assert c1[0] == 0.99 and c2[0] == -1.0


def test_selection_probabilities() -> None:
    f = np.array([1.0, 5.0, 3.0, 0.0])
    p = normgeom_probabilities(f, 0.1)
    assert p.sum() == pytest.approx(1.0) and np.argmax(p) == 1 and p[1] > p[2] > p[0] > p[3]
    pr = roulette_probabilities(f)
    assert np.allclose(pr, f / f.sum())
    idx = select(f, np.random.default_rng(0), "normgeom")
    assert idx.shape == (4,)


def _sphere(pop):
    return 100.0 - ((pop - 0.3) ** 2).sum(axis=1), np.zeros(len(pop))


def test_ga_deterministic_elitist_and_converges() -> None:
    lo, hi = np.full(5, -1.0), np.full(5, 1.0)
    cfg = GaConfig(pop_size=30, generations=40)
    r1 = run_ga(_sphere, lo, hi, cfg, np.random.default_rng(7))
    r2 = run_ga(_sphere, lo, hi, cfg, np.random.default_rng(7))
    assert np.array_equal(r1.best_x, r2.best_x) and r1.history_best == r2.history_best
    assert all(b >= a for a, b in itertools.pairwise(r1.history_best))
    assert r1.best_fitness > 99.95
    assert r1.evaluations == 30 * 41


def test_cmaes_bounded() -> None:
    lo, hi = np.full(5, -1.0), np.full(5, 1.0)
    res = run_cmaes(_sphere, lo, hi, 12, 40, seed=1)
    assert np.all(res.best_x >= lo) and np.all(res.best_x <= hi)
    assert res.best_fitness > 99.9


def test_yaml_config() -> None:
    cfg = ga_config_from_yaml(pop_size=20)
    assert cfg.pop_size == 20 and cfg.generations == 250 and cfg.counts["heuristic_crossover"] > 0


def test_operators_get_distinct_members_and_counts_scale() -> None:
    cfg = ga_config_from_yaml()
    counts = scaled_counts(cfg, cfg.pop_size)
    members = sum(2 * v for k, v in counts.items() if k.endswith("crossover")) + sum(
        v for k, v in counts.items() if k.endswith("mutation"))
    assert members <= cfg.pop_size  # one operator per member and generation at the default size
    small = scaled_counts(cfg, 20)
    assert all(v >= 1 for v in small.values()) and sum(small.values()) < sum(counts.values())
    from tfs_pattern_gen.core.ga import _Slots

    slots = _Slots(10, np.random.default_rng(0))
    taken = np.concatenate([slots.take(2) for _ in range(5)])
    assert sorted(taken.tolist()) == list(range(10))


def test_best_so_far_prefers_a_pattern_that_keeps_every_constraint() -> None:
    from tfs_pattern_gen.core.ga import _best_index, _better

    assert _better(1200.0, 0.0, 1300.0, 0.01)  # feasible beats a fitter pattern that breaks a constraint
    assert not _better(1300.0, 0.01, 1200.0, 0.0)
    assert _better(1300.0, 0.0, 1200.0, 0.0) and _better(1300.0, 2.0, 1200.0, 1.0)
    fit, pen = np.array([1300.0, 1200.0, 1250.0]), np.array([0.5, 0.0, 0.0])
    assert _best_index(fit, pen) == 2
    assert _best_index(fit, np.ones(3)) == 0


def test_fitness_proportional_selection_expected_counts() -> None:
    # Section 3.3.1 / after eq 3.27: each member drawn with probability f_i / sum f.
    f = np.array([100.0, 300.0, 600.0, 1000.0])
    rng = np.random.default_rng(11)
    draws = 4000
    counts = np.zeros(f.size)
    for _ in range(draws):
        counts += np.bincount(select(f, rng, "roulette"), minlength=f.size)
    expected = draws * f.size * f / f.sum()
    sigma = np.sqrt(expected * (1 - f / f.sum()))
    assert np.all(np.abs(counts - expected) < 4 * sigma)


@pytest.mark.parametrize("k", [1, 3, 5])
def test_elitism_keeps_k_individuals(k: int) -> None:
    # Every member is mutated each generation and a member never seen before scores 0, so
    # only elitism can carry a scoring member over: exactly the k best must come through.
    lo, hi = np.full(3, -1.0), np.full(3, 1.0)
    rng0 = np.random.default_rng(3)
    initial = rng0.uniform(lo, hi, size=(20, 3))
    seen: dict[bytes, float] = {m.tobytes(): 1000.0 - i for i, m in enumerate(initial)}

    def first_seen_only(pop):  # members never seen before score 0
        return np.array([seen.get(m.tobytes(), 0.0) for m in pop]), np.zeros(len(pop))

    cfg = GaConfig(pop_size=20, generations=4, elitism=k, counts={"uniform_mutation": 20}, counts_pop=20)
    history: list[np.ndarray] = []

    def record(g, best, mean, pen):
        history.append(np.array([best, mean]))

    res = run_ga(first_seen_only, lo, hi, cfg, np.random.default_rng(5), record, initial=initial)
    assert res.best_fitness == 1000.0
    top_k = sum(1000.0 - i for i in range(k))
    assert history[-1][1] == pytest.approx(top_k / 20)


def test_ga_defaults_are_the_thesis_set() -> None:
    cfg = ga_config_from_yaml()
    assert (cfg.pop_size, cfg.generations, cfg.selection) == (150, 250, "roulette")  # table 4.2, 3.3.1
    assert set(cfg.counts) == {"heuristic_crossover", "simple_crossover", "arithmetic_crossover",
                               "multi_nonuniform_mutation", "uniform_mutation", "boundary_mutation"}  # table 4.2
    op2 = ga_config_from_yaml(objective_code="op2")
    assert set(op2.counts) == set(cfg.counts) - {"boundary_mutation"}  # tables 4.5, 4.6
    assert GaConfig().selection == "roulette" and set(GaConfig().counts) == set(cfg.counts)

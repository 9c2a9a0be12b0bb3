"""``tfs fit``'s rules (tfs_controller.fit): targets, the v0 grid and the choice of v0."""

from __future__ import annotations

import itertools
import math

import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_controller.fit import (
    STEP_PER_LEG,
    V0_MARGIN_MPS,
    choose_v0,
    good_walk,
    targets_for,
    v0_grid,
)
from tfs_pattern_gen.core.natural_frequency import estimate_natural_frequency

ROBOT = load_robot("nusbip")


def _row(v0: float, fell: bool = False, period: int | None = 1, speed: float = 0.45) -> dict:
    return {"v0_mps": v0, "fell": fell, "limit_cycle_period_steps": period, "mean_speed_mps": speed}


def test_default_targets_scale_the_step_to_the_leg_and_follow_the_natural_frequency() -> None:
    t = targets_for(ROBOT, None, None)
    assert t.step_length_m == pytest.approx(STEP_PER_LEG * 0.6) == pytest.approx(0.33)
    nat = estimate_natural_frequency(ROBOT, 0.33)
    assert t.omega_h_rad_s == pytest.approx(nat.omega_h_rad_s)
    assert t.speed_mps == pytest.approx(t.step_length_m * t.omega_h_rad_s / math.pi)


def test_user_targets_win() -> None:
    both = targets_for(ROBOT, 0.3, 0.4)
    assert (both.step_length_m, both.speed_mps) == (0.3, 0.4)
    assert both.omega_h_rad_s == pytest.approx(math.pi * 0.4 / 0.3)
    speed_only = targets_for(ROBOT, None, 0.4)
    assert speed_only.speed_mps == 0.4
    assert speed_only.step_length_m == pytest.approx(0.4 * math.pi / speed_only.omega_h_rad_s)


def test_v0_grid_spans_the_planned_speed() -> None:
    grid = v0_grid(0.45)
    assert grid[0] <= 0.5 * 0.45 + 0.025 and grid[-1] >= 3.5 * 0.45 - 0.025
    assert all(b - a == pytest.approx(0.05) for a, b in itertools.pairwise(grid))


def test_good_walk_needs_no_fall_a_one_step_cycle_and_the_planned_speed() -> None:
    assert good_walk(_row(0.8), 0.45)
    assert not good_walk(_row(0.8, fell=True), 0.45)
    assert not good_walk(_row(0.8, period=2), 0.45)
    assert not good_walk(_row(0.8, speed=0.2), 0.45)  # 56 % slow


def test_chosen_v0_has_its_margin_inside_the_widest_good_run() -> None:
    rows = [_row(0.3 + 0.05 * i) for i in range(15)]  # 0.30 .. 1.00
    rows[2] = _row(0.4, fell=True)  # splits off 0.30-0.35
    rows[12] = _row(0.9, speed=0.1)  # converges (in the converging range) but too slow: splits the good run
    converging, v0 = choose_v0(rows, 0.45)
    assert converging == [pytest.approx(0.45), pytest.approx(1.0)]
    assert v0 == pytest.approx(0.65)  # the middle of the good run 0.45-0.85
    good = [r["v0_mps"] for r in rows if good_walk(r, 0.45)]
    for v in (v0 - V0_MARGIN_MPS, v0, v0 + V0_MARGIN_MPS):
        assert any(abs(v - g) < 1e-9 for g in good)


def test_no_v0_when_the_good_run_is_narrower_than_the_margin() -> None:
    rows = [_row(0.5), _row(0.55), _row(0.6, fell=True), _row(0.65)]
    assert choose_v0(rows, 0.45)[1] is None


def test_strict_gain_score_asks_for_the_walk_summarys_one_step_cycle() -> None:
    from types import SimpleNamespace

    from tfs_controller.gain_search import episode_score

    pattern = SimpleNamespace(step_period_s=0.7)
    # The last four within 5 % (the search's lenient test) but alternating: a two-step cycle.
    speeds = [1.0] * 7 + [1.045, 1.0, 1.045]
    res = SimpleNamespace(sim_time_s=20.0, fell=False, touchdowns=30, distance_m=6.0, touchdown_speeds_mps=speeds)
    assert episode_score(res, pattern, 20.0) == pytest.approx(3.0)
    assert 2.0 < episode_score(res, pattern, 20.0, strict=True) < 2.5  # just beyond the summary's 3 %
    res.touchdown_speeds_mps = [1.0] * 10
    assert episode_score(res, pattern, 20.0, strict=True) == pytest.approx(3.0)
    res.touchdown_speeds_mps = [1.0, 1.05] * 5  # within the summary's 3 % (2.4 %), with little margin
    assert episode_score(res, pattern, 20.0, strict=True) == pytest.approx(2.0 + (0.045 - 0.025 / 1.025) / 0.03)


def test_gain_score_with_a_planned_speed_rewards_walking_at_it() -> None:
    from types import SimpleNamespace

    from tfs_controller.gain_search import SPEED_TOLERANCE, episode_score

    pattern = SimpleNamespace(step_period_s=0.7)
    res = SimpleNamespace(sim_time_s=20.0, fell=False, touchdowns=30, distance_m=6.0,
                          touchdown_speeds_mps=[1.0] * 10)  # 0.3 m/s mean
    assert episode_score(res, pattern, 20.0, strict=True, planned_mps=0.3) == pytest.approx(4.0)
    too_fast_plan = 0.3 / (1.0 - SPEED_TOLERANCE) * 1.01  # walks 1 % beyond the tolerance below it
    assert episode_score(res, pattern, 20.0, strict=True, planned_mps=too_fast_plan) == pytest.approx(3.0)
    res.fell, res.sim_time_s = True, 10.0
    assert episode_score(res, pattern, 20.0, strict=True, planned_mps=0.3) == pytest.approx(0.5)


def test_the_rule_basin_is_skipped_when_too_few_screening_walks_are_good() -> None:
    from tfs_controller.fit import MIN_GOOD_SCREEN, Candidate, screen_promises_v0

    cand = Candidate(0, {}, 0.45)
    cand.screen = [_row(0.3), _row(0.6, speed=0.1), _row(0.9, fell=True), _row(1.2, speed=0.1)]
    assert sum(good_walk(r, 0.45) for r in cand.screen) == 1 < MIN_GOOD_SCREEN
    assert not screen_promises_v0(cand)
    cand.screen[1] = _row(0.6)
    assert screen_promises_v0(cand)


def test_the_basin_kept_is_the_widest_converging_one_that_gives_a_v0() -> None:
    from tfs_controller.fit import Candidate, basin_rank

    def cand(seed: int, score: float) -> Candidate:
        c = Candidate(seed, {"fitness": 1.0}, 0.45)
        c.screen, c.screen_score = [_row(0.3), _row(0.6), _row(0.9), _row(1.2)], score
        return c

    full = [_row(0.25 + 0.05 * i) for i in range(30)]  # 0.25 .. 1.70, every v0 converges
    holed = [dict(r, fell=True) if round(r["v0_mps"], 2) in (0.4, 0.45, 1.2, 1.25) else r for r in full]
    slow = [_row(r["v0_mps"], speed=0.1) for r in full]  # converges everywhere, never near the plan
    best_screened, other, slow_one = cand(0, 16.0), cand(1, 15.0), cand(2, 15.5)
    ranks = {"holed": basin_rank(best_screened, holed), "full": basin_rank(other, full),
             "slow": basin_rank(slow_one, slow)}
    assert max(ranks, key=ranks.__getitem__) == "full"  # wider beats better screened
    assert ranks["slow"] < ranks["holed"]  # no v0 with its margin: last, however wide
    assert basin_rank(best_screened, full) > basin_rank(other, full)  # a tie in width: the screening decides

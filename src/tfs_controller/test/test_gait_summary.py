"""Gait summary functions on synthetic arrays."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tfs_controller.cli.sweep_cmd import converging_range, steps_to_converge
from tfs_controller.core.support import FOOT_SWITCHES, LEFT, RIGHT
from tfs_controller.gait_summary import (
    GaitArrays,
    cost_of_transport,
    limit_cycle_period,
    summarize_arrays,
    touchdowns,
    velocity_min_phase,
)


def test_limit_cycle_period() -> None:
    assert limit_cycle_period([0.7] * 12) == 1
    assert limit_cycle_period([0.7, 0.71] * 6) == 1  # within 3 %
    assert limit_cycle_period([0.6, 0.8] * 6) == 2  # odd and even differ, each steady
    assert limit_cycle_period(list(np.linspace(0.4, 0.9, 12))) is None  # drifting
    assert limit_cycle_period([0.7] * 9) is None  # too few steps


def test_velocity_min_phase_and_cost_of_transport() -> None:
    step = np.concatenate([np.linspace(1.0, 0.5, 30), np.linspace(0.5, 1.0, 70)])  # min at 30 %
    vx = np.tile(step, 5)
    td = np.arange(0, 501, 100)
    assert velocity_min_phase(vx, td) == pytest.approx(0.29, abs=0.02)
    effort = np.full((10, 6), 2.0)
    qd = np.full((10, 6), -0.5)
    # 6 joints x 1 W x 10 ticks x 0.1 s = 6 J over m g d = 1 x 9.81 x 1.
    assert cost_of_transport(effort, qd, np.full(10, 0.1), 1.0, 1.0) == pytest.approx(6.0 / 9.81)
    assert cost_of_transport(effort, qd, np.full(10, 0.1), 1.0, 0.0) is None


def _synthetic(steps: int = 14, period: int = 700) -> GaitArrays:
    n = steps * period + 200
    t = np.arange(n) * 0.001
    sw = np.zeros((n, 8))
    stance = RIGHT
    for i in range(n):
        k, r = divmod(i, period)
        leg = RIGHT if k % 2 == 0 else LEFT  # right lands at k = 0 (the start), then left, ...
        sw[i, list(FOOT_SWITCHES[leg])] = 1
        if r < 50:  # double support just after a touch-down
            sw[i, list(FOOT_SWITCHES[1 - leg])] = 1
    del stance
    vx = 0.5 + 0.2 * np.cos(2 * np.pi * (t % 0.7) / 0.7)  # fastest at touch-down, slowest mid-step
    x = np.cumsum(vx) * 0.001
    return GaitArrays(t, sw, x, np.full(n, 0.6), vx, np.full(n, 0.01), np.zeros((n, 6)), np.zeros((n, 6)))


def test_touchdowns_and_summary_on_a_synthetic_gait() -> None:
    a = _synthetic()
    idx, legs = touchdowns(a.t_s, a.switches)
    assert list(legs[:3]) == [LEFT, RIGHT, LEFT]
    assert np.allclose(np.diff(idx), 700, atol=3)
    s = summarize_arrays(a, mass_kg=36.0, duration_s=float(a.t_s[-1] + 0.001))
    assert not s["fell"] and s["steps"] == 14
    assert s["step_period_s"] == pytest.approx(0.7, abs=0.005)
    assert s["step_length_m"] == pytest.approx(0.35, abs=0.01)
    assert s["limit_cycle_period_steps"] == 1
    assert s["velocity_min_phase"] == pytest.approx(0.5, abs=0.02)
    assert s["trunk_pitch_max_abs_rad"] == pytest.approx(0.01)
    assert s["mean_speed_mps"] == pytest.approx(0.5, abs=0.02)


def test_a_short_run_counts_as_a_fall() -> None:
    a = _synthetic(steps=4)
    s = summarize_arrays(a, mass_kg=36.0, duration_s=30.0)
    assert s["fell"] and s["fall_time_s"] == pytest.approx(a.t_s[-1] + 0.001)


def test_sweep_helpers() -> None:
    assert steps_to_converge([1.0, 0.8, 0.75, 0.7] + [0.7] * 10, 1) == 3
    assert steps_to_converge([0.7] * 12, 1) == 0
    assert steps_to_converge([0.7] * 12, None) is None
    rows = [{"v0_mps": v, "converged": c} for v, c in
            [(0.2, False), (0.3, True), (0.4, False), (0.5, True), (0.6, True), (0.7, True), (0.8, False)]]
    assert converging_range(rows) == [0.5, 0.7]


@pytest.mark.parametrize("push", [[], ["1.0:1.3:-150"]])  # a walk, and a fall backward
def test_a_walk_summarised_live_equals_the_one_summarised_from_its_bag(tmp_path, push: list[str]) -> None:
    """``walk_once`` with no bag (gait_summary.GaitLog, what ``tfs fit`` walks) gives the summary
    ``tfs walk`` computes from the recorded bag, value for value."""
    from tfs_controller.cli.walk_cmd import walk_once

    recorded = walk_once("nusbip", "flat", "x_sym", 0.8, 12.0, push, 0, tmp_path / "bag")
    live = walk_once("nusbip", "flat", "x_sym", 0.8, 12.0, push, 0, None)
    assert live["bag"] is None and live["message_counts"] == {}
    assert recorded["fell"] == bool(push) and recorded["steps"] >= 1
    for key in recorded:
        if key not in ("bag", "message_counts"):
            assert live[key] == recorded[key], key


def test_a_graph_walk_without_a_bag_is_refused() -> None:
    from tfs_controller.cli.walk_cmd import walk_once

    with pytest.raises(ValueError, match="always recorded"):
        walk_once("nusbip", "flat", "x_sym", 0.8, 1.0, [], 0, None, mode="graph")


def test_lateral_speed_spread_is_per_landing_leg_and_needs_50_touchdowns() -> None:
    from tfs_controller.gait_summary import lateral_speed_spread

    legs = np.arange(50) % 2
    two_step = np.where(legs == 0, -0.30, 0.20)  # left and right landings need not mirror
    assert lateral_speed_spread(two_step, legs) == pytest.approx(0.0, abs=1e-12)
    wobbly = two_step * np.where(np.arange(50) == 49, 1.1, 1.0)  # one right landing 10 % faster
    mean = 0.2 + 0.02 / 25
    assert np.isclose(lateral_speed_spread(wobbly, legs), (0.22 - mean) / mean, rtol=1e-9)
    assert lateral_speed_spread(two_step[:49], legs[:49]) is None


@given(yaw=st.floats(-3.0, 3.0), vx=st.floats(-2.0, 2.0), vy=st.floats(-2.0, 2.0))
def test_heading_lateral_velocity_turns_with_the_trunk(yaw: float, vx: float, vy: float) -> None:
    from tfs_controller.gait_summary import heading_lateral_velocity

    quat = np.array([[0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)]])  # xyzw, a pure yaw
    wx, wy = np.cos(yaw) * vx - np.sin(yaw) * vy, np.sin(yaw) * vx + np.cos(yaw) * vy  # heading -> world
    assert np.isclose(heading_lateral_velocity(quat, [wx], [wy])[0], vy, atol=1e-9)

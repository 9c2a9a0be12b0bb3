"""The project's own GAOFSF patterns walk (issue 4): flat, +10 deg and -10 deg, 30 s each.

The patterns are the shipped ``tfs optimize`` results (patterns/*.yaml, each
with the command that made it; slope_up10's posture genes c_h, c_k then
searched by walking, ``tfs posture``, its ``posture`` block); the gains are the derived rule
(core.gains, config/gain_rule.yaml), nothing per pattern. In-process
episodes, no bag (about 1 s of wall time each).
"""

from __future__ import annotations

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import run_episode
from tfs_controller.gait_summary import limit_cycle_period
from tfs_pattern_gen.core.pattern_file import load_pattern

CASES = {  # pattern: (terrain, initial speeds m/s)
    "flat_op1": ("flat", (0.6, 0.8)),
    "slope_up10": ("slope:10", (0.5, 0.8)),
    "slope_down10": ("slope:-10", (0.6, 0.8)),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_ga_pattern_walks_30_s(name: str) -> None:
    terrain, v0s = CASES[name]
    pf = load_pattern(name)
    assert "tfs optimize" in pf.meta["command"]
    for v0 in v0s:
        res = run_episode(load_robot("nusbip"), parse_terrain(terrain), pf.pattern, v0, 30.0,
                          slope_rad=pf.slope_rad)
        assert not res.fell, f"{name} v0 {v0}: fell at {res.fall_time_s} s ({res.fall_reason})"
        assert res.distance_m > 3.0, f"{name} v0 {v0}: walked only {res.distance_m:.2f} m"
        expected = 30.0 / pf.pattern.step_period_s
        assert res.touchdowns >= 0.7 * expected
        assert np.all(np.asarray(res.touchdown_speeds_mps[-10:]) > 0.0)


@pytest.mark.parametrize("v0", [0.4, 0.85])
def test_the_category_2_pattern_converges_to_a_two_step_cycle(v0: float) -> None:
    """Thesis 4.3.2: a pattern planned with uneven speed before and after X = 0 entrains a
    two-step limit cycle (odd and even touch-down speeds each steady, different from each other)."""
    pf = load_pattern("x_cat2")
    res = run_episode(load_robot("nusbip"), parse_terrain("flat"), pf.pattern, v0, 30.0)
    assert not res.fell
    speeds = np.asarray(res.touchdown_speeds_mps[-10:])
    assert limit_cycle_period(speeds) == 2
    assert abs(speeds[0::2].mean() - speeds[1::2].mean()) > 0.1  # 0.73 against 0.60 m/s


@pytest.mark.parametrize("v0", [0.3, 0.8, 1.2])
def test_the_category_1_pattern_converges_to_a_one_step_cycle(v0: float) -> None:
    """Thesis 4.3.1: a pattern with uniform planned speed and an asymmetric end posture (x_cat1)
    entrains a one-step limit cycle, V_0i = V_ti, from low and high initial speeds."""
    pf = load_pattern("x_cat1")
    res = run_episode(load_robot("nusbip"), parse_terrain("flat"), pf.pattern, v0, 30.0)
    assert not res.fell
    assert limit_cycle_period(np.asarray(res.touchdown_speeds_mps[-10:])) == 1

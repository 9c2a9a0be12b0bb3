"""Thesis 5.3.1: the three undulating terrains walk through with slope adaptation (issue 6).

``tfs walk ros2_ws/scenarios/undulating_N.yaml`` in-process, no bag: x_sym with the
supervisor (slope sensed from the landed foot, eq 5.18 as the fallback; c_h, c_k
from config/slope_regression.yaml). Walking through = no fall, and the trunk ends
at least a metre past the terrain's last slope change, still stepping forward.
"""

from __future__ import annotations

import pytest

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.scenario import load_scenario
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import make_supervisor, run_episode
from tfs_pattern_gen.core.pattern_file import load_pattern


@pytest.mark.parametrize("name", ["undulating_1", "undulating_2", "undulating_3"])
def test_undulating_terrain_walks_through(name: str) -> None:
    sc = load_scenario(name)
    robot, pf, terrain = load_robot(sc.robot), load_pattern(sc.pattern), parse_terrain(sc.terrain)
    supervisor = make_supervisor(robot, pf.pattern, pf.slope_rad, pf.name)
    res = run_episode(robot, terrain, pf.pattern, sc.v0_mps, sc.duration_s, slope_rad=pf.slope_rad,
                      supervisor=supervisor)
    assert not res.fell, f"{name}: fell at {res.fall_time_s} s ({res.fall_reason}) after {res.touchdowns} steps"
    last_break = terrain.breakpoints[-1][0]
    start_x = -0.1  # the trunk starts about here (a right touch-down over x = 0)
    assert start_x + res.distance_m > last_break + 1.0, f"{name}: reached {res.distance_m:.2f} m only"
    assert min(res.touchdown_step_lengths_m[-4:]) > 0.05
    # The supervisor adapted the posture on the slopes (c_h, c_k changes), as the thesis's does.
    assert any(name_ == "c_h_rad" for _, _, name_, _ in res.applied_changes)

"""Posture search (thesis 5.3 by walking episodes): the choice rule and one real cell."""

from __future__ import annotations

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import run_episode
from tfs_controller.posture_search import Cell, PostureGrid, choose, evaluate_grid
from tfs_pattern_gen.core.pattern_file import load_pattern


def _cells(grid: PostureGrid, walking: dict[tuple[float, float], float]) -> list[Cell]:
    return [Cell(h, k, (h, k) in walking, walking.get((h, k), -0.5), [None], [20], 0.2)
            for h in grid.c_h for k in grid.c_k]


def test_grid_spans_both_ends() -> None:
    g = PostureGrid.spanning((-0.1, 0.1, 0.05), (0.0, 0.2, 0.1))
    assert g.c_h == (-0.1, -0.05, 0.0, 0.05, 0.1) and g.c_k == (0.0, 0.1, 0.2)
    with pytest.raises(ValueError):
        PostureGrid.spanning((0.1, -0.1, 0.05), (0.0, 0.2, 0.1))


def test_choice_prefers_the_robust_cell_nearest_the_reference() -> None:
    g = PostureGrid.spanning((-0.3, 0.3, 0.1), (0.0, 0.2, 0.1))
    # A lone walking cell at the reference and the target speed; a walking block (c_h 0 .. 0.3) slower.
    walking = {(-0.3, 0.0): 0.27}
    walking |= {(h, k): 0.2 for h in (0.0, 0.1, 0.2, 0.3) for k in (0.0, 0.1, 0.2)}
    walking[(0.0, 0.2)] = 0.24
    chosen, robust = choose(_cells(g, walking), g, target_speed_mps=0.27, reference=(-0.3, 0.0))
    assert robust and chosen is not None
    # The lone cell's neighbours fail, and so does (-0.1, k) beside the block's c_h 0 column:
    # the nearest cell whose neighbours all walk is (0.1, 0).
    assert (chosen.c_h, chosen.c_k) == (0.1, 0.0)


def test_choice_falls_back_to_the_nearest_walking_cell_then_none() -> None:
    g = PostureGrid.spanning((-0.2, 0.2, 0.1), (0.0, 0.2, 0.1))
    cells = _cells(g, {(-0.2, 0.0): 0.1, (0.2, 0.2): 0.25})
    chosen, robust = choose(cells, g, target_speed_mps=0.27, reference=(0.1, 0.2))
    assert not robust and chosen is not None and (chosen.c_h, chosen.c_k) == (0.2, 0.2)
    assert choose(_cells(g, {}), g, 0.27, (0.0, 0.0)) == (None, False)


def test_shipped_up_slope_posture_walks_and_the_planned_one_does_not() -> None:
    """slope_up10's searched (c_h, c_k) walks 8 s up 10 degrees; the GA's planned values roll back."""
    pf = load_pattern("slope_up10")
    posture = pf.meta["posture"]
    assert "tfs posture slope_up10 --slope 10" in posture["command"]
    chosen = (pf.pattern.c_h, pf.pattern.c_k)
    planned = (posture["planned_c_h"], posture["planned_c_k"])
    assert planned == (float(pf.pattern.chromosome[15]), float(pf.pattern.chromosome[16]))
    for (h, k), walks in ((chosen, True), (planned, False)):
        grid = PostureGrid((float(h),), (float(k),))  # type: ignore[arg-type]
        (cell,) = evaluate_grid("nusbip", "slope_up10", "slope:10", pf.slope_rad, grid, [0.5], 8.0, workers=1)
        assert cell.walks is walks, (h, k, cell)


def test_a_step_length_target_replaces_the_speed_match() -> None:
    g = PostureGrid.spanning((-0.2, 0.2, 0.1), (0.0, 0.2, 0.1))
    walking = {(h, k): 0.4 for h in (-0.2, -0.1, 0.0, 0.1, 0.2) for k in (0.0, 0.1, 0.2)}
    cells = _cells(g, walking)  # every cell walks, 0.2-m steps
    long_steps = {(-0.2, 0.2): 0.27, (0.2, 0.2): 0.25, (0.1, 0.0): 0.23}
    for c in cells:
        c.step_length_m = long_steps.get((c.c_h, c.c_k), c.step_length_m)
    chosen, robust = choose(cells, g, target_speed_mps=0.4, reference=(0.1, 0.1), min_step_m=0.24)
    # Only two corner cells step 0.24 m or more, both robust (every neighbour walks): the nearer one.
    assert robust and chosen is not None and (chosen.c_h, chosen.c_k) == (0.2, 0.2)
    assert choose(cells, g, 0.4, (0.0, 0.0), min_step_m=0.3) == (None, False)
    # Without the target the speed match decides, every cell alike: the reference itself.
    chosen, _ = choose(cells, g, 0.4, (0.0, 0.0))
    assert chosen is not None and (chosen.c_h, chosen.c_k) == (0.0, 0.0)


def test_shipped_long_step_up_slope_gait_steps_the_thesis_length() -> None:
    """x_sym_up10 (x_sym at R 1.2, postured by walking for steps of at least 0.26 m) walks up
    10 degrees in steps of at least 0.24 m (the thesis's up-slope gait: 0.26 m at 0.27 m/s)."""
    pf = load_pattern("x_sym_up10")
    assert (pf.pattern.R_I, pf.pattern.R_II) == (1.2, 1.2)
    grid = PostureGrid((float(pf.pattern.c_h),), (float(pf.pattern.c_k),))  # type: ignore[arg-type]
    (cell,) = evaluate_grid("nusbip", "x_sym_up10", "slope:10", pf.slope_rad, grid, [0.5], 10.0, workers=1)
    assert cell.walks and cell.step_length_m is not None and cell.step_length_m >= 0.24, cell
    assert cell.mean_speed_mps >= 0.25, cell


@pytest.mark.parametrize("name, omega, scale, speed, step", [("x_sym_mid", 5.0, 1.3, 0.70, 0.32),
                                                          ("x_sym_fast", 6.0, 1.3, 0.85, 0.38)])
def test_shipped_fast_gaits_walk_at_their_speeds(name: str, omega: float, scale: float, speed: float,
                                                 step: float) -> None:
    """x_sym_mid and x_sym_fast (x_sym at a higher omega_h and R 1.3, postured by walking for walks
    that settle into a limit cycle, tfs posture --converged) walk 15 s flat at their speeds."""
    pf = load_pattern(name)
    assert pf.pattern.omega_h_rad_s == omega and (pf.pattern.R_I, pf.pattern.R_II) == (scale, scale)
    res = run_episode(load_robot("nusbip"), parse_terrain("flat"), pf.pattern, 0.5, 15.0)
    assert not res.fell, (res.fall_time_s, res.fall_reason)
    t, vx = np.asarray(res.trace_t_s), np.asarray(res.trace_vx_mps)
    assert vx[t >= 10.0].mean() > speed
    assert min(res.touchdown_step_lengths_m[-6:]) > step

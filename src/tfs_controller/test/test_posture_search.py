"""Posture search (thesis 5.3 by walking episodes): the choice rule and one real cell."""

from __future__ import annotations

import pytest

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

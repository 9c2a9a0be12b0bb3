"""Planned against walked ZMP (tfs_controller.limit_cycle_zmp, thesis 4.4)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_controller.limit_cycle_zmp import PHASE, ZmpComparison, across_patterns, planned_zmp, walked_zmp
from tfs_pattern_gen.core.pattern_file import load_pattern

ROBOT = load_robot("nusbip")


def test_the_planned_zmp_runs_from_behind_the_heel_to_ahead_of_the_toe() -> None:
    """x_sym's plan (fig. 4.6b): the ZMP starts behind the ankle and ends ahead of it, leaving the
    sole at both ends (the thesis: "outside the supporting polygon")."""
    z = planned_zmp(load_pattern("x_sym").pattern, ROBOT)
    assert z.shape == PHASE.shape and np.all(np.isfinite(z))
    assert z[0] < -ROBOT.foot.heel_length_m and z[-1] > ROBOT.foot.toe_length_m


def test_the_walked_zmp_stays_on_the_sole_and_follows_the_plan(tmp_path: Path) -> None:
    from tfs_controller.cli.walk_cmd import walk_once

    walk_once("nusbip", "flat", "x_sym", 0.8, 10.0, [], 0, tmp_path / "bag")
    walked, used = walked_zmp(tmp_path / "bag", ROBOT)
    assert used == 10
    inner = walked[5:-5]  # the centre of pressure cannot leave the sole (bar the impacts' first ticks)
    assert np.all(inner >= -ROBOT.foot.heel_length_m - 0.01) and np.all(inner <= ROBOT.foot.toe_length_m + 0.01)
    c = ZmpComparison("x_sym", planned_zmp(load_pattern("x_sym").pattern, ROBOT), walked, used)
    assert c.r > 0.5
    assert np.ptp(c.walked_m) < np.ptp(c.planned_m)  # "shrunk inside the planned ZMP area" (4.4)


def test_across_patterns_needs_three() -> None:
    line = [ZmpComparison(f"p{i}", PHASE + i, 0.5 * PHASE + 2 * i, 10) for i in range(3)]
    assert across_patterns(line[:2]) is None
    assert across_patterns(line) == pytest.approx(1.0)
    assert line[0].r == pytest.approx(1.0)

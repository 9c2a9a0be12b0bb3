"""The asymmetric patterns of thesis 4.3 (eqs 4.6-4.9) plan what the thesis says of them.

Their files were transcribed from a garbled text extraction (each file says how); these
are the stated properties the readings were checked against, in the planned motion.
Category 1 (x_asym1, x_asym2): uniform velocity, asymmetric end posture |x-| != |x+|.
Category 2 (x_asym3, x_asym4): symmetric end posture, asymmetric velocity.
"""

from __future__ import annotations

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_pattern_gen.core.pattern_file import load_pattern
from tfs_pattern_gen.core.planned_motion import plan_step


def _planned(name: str) -> tuple[float, float, float, float, float]:
    """(|x-|, |x+|, mean trunk speed before X = 0, after it, step length)."""
    pf = load_pattern(name)
    p = plan_step(pf.pattern.chromosome, pf.pattern.omega_h_rad_s, load_robot("nusbip"))
    step = p.in_step
    cg, v, s = p.cg_pos[0, 0][step], p.trunk_vel_x[0][step], p.s[step]
    before = s < p.cg_cross_s[0]
    return abs(cg[0]), abs(cg[-1]), float(v[before].mean()), float(v[~before].mean()), float(p.step_length_m[0])


@pytest.mark.parametrize("name", ["x_asym1", "x_asym2"])
def test_category_1_plans_uniform_speed_and_an_asymmetric_end_posture(name: str) -> None:
    x_minus, x_plus, v_before, v_after, step = _planned(name)
    assert x_plus - x_minus > 0.05  # the CG ends the step further past the ankle than it began
    assert abs(v_before - v_after) < 0.05
    assert 0.24 < step < 0.30  # "similar step-length as that of the B_sym" (x_sym: 0.30 m planned)


@pytest.mark.parametrize("name", ["x_asym3", "x_asym4"])
def test_category_2_plans_a_symmetric_end_posture_and_asymmetric_speed(name: str) -> None:
    x_minus, x_plus, v_before, v_after, step = _planned(name)
    assert abs(x_plus - x_minus) < 0.02
    assert abs(v_before - v_after) > 0.06
    assert 0.30 < step < 0.35


def test_x_asym3_is_the_more_asymmetric_in_speed() -> None:
    d3 = abs(np.subtract(*_planned("x_asym3")[2:4]))
    d4 = abs(np.subtract(*_planned("x_asym4")[2:4]))
    assert d3 > d4


def test_the_projects_category_1_pattern_plans_what_table_4_3_and_our_level_asked_of_it() -> None:
    """x_cat1 (tfs optimize --weights asym1 --step-length 0.27 --speed 0.36, asym1_walkable's end-posture
    level of 50 mm): uniform speed, the CG ends the step 50 mm further past the ankle than it began."""
    x_minus, x_plus, v_before, v_after, step = _planned("x_cat1")
    assert x_plus - x_minus == pytest.approx(0.05, abs=0.002)
    assert abs(v_before - v_after) < 0.01 and v_before == pytest.approx(0.36, abs=0.015)
    assert step == pytest.approx(0.27, abs=0.01)


def test_the_projects_category_2_pattern_plans_what_table_4_4_asked_of_it() -> None:
    """x_cat2 (tfs optimize --weights asym2 --speed 0.47 --speed-after 0.43): symmetric end posture,
    the two planned speeds, the thesis's step."""
    x_minus, x_plus, v_before, v_after, step = _planned("x_cat2")
    assert abs(x_plus - x_minus) < 0.005
    assert v_before == pytest.approx(0.47, abs=0.015) and v_after == pytest.approx(0.43, abs=0.015)
    assert step == pytest.approx(0.33, abs=0.01)

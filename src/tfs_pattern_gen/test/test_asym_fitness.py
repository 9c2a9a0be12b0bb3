"""The GAOFSF set-ups of tables 4.3 and 4.4 (asymmetric patterns, section 4.3): equivalent levels
in s1, two speeds in f3, and Op2's f5 as op1's fourth term."""

from __future__ import annotations

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_pattern_gen.core.fitness import FitnessConfig, evaluate, load_config, objective_names
from tfs_pattern_gen.core.pattern_file import load_pattern

ROBOT = load_robot("nusbip")


def _evaluate(name: str, cfg: FitnessConfig):  # type: ignore[no-untyped-def]
    pf = load_pattern(name)
    return evaluate(pf.pattern.chromosome, pf.pattern.omega_h_rad_s, ROBOT, 0.0, cfg)


@pytest.mark.parametrize("objective", ["op1", "op1_walkable"])
def test_category_2_adds_op2s_f5_the_end_posture_symmetry_of_eq_3_17(objective: str) -> None:
    cat2 = load_config(objective, section="asym2", step_length_m=0.33, speed_m_s=0.5, speed_after_m_s=0.42)
    assert len(cat2.w) == 4 and cat2.a_min == 10 and cat2.b_min == 6  # table 4.4
    res = _evaluate("x_asym1", cat2)
    assert res.f.shape == (1, 4) and objective_names(4)[3] == "f5"
    op2 = _evaluate("x_asym1", load_config("op2", step_length_m=0.33, speed_m_s=0.5))
    unit = 1000.0 if objective.endswith("walkable") else 1.0  # mm in the walkable reading
    assert res.f[0, 3] == pytest.approx(unit * op2.f[0, 1])  # op2's f2 is eq 3.17 (the thesis's f5)
    assert res.objective[0] == pytest.approx(res.f[0] @ np.asarray(cat2.w))


def test_category_2_speeds_score_a_pattern_planned_with_them_better() -> None:
    """x_asym3 plans 0.50 m/s before X = 0 and 0.42 after (test_asym_patterns): f3 with those two
    speeds is smaller than with one speed for both halves."""
    uneven = _evaluate("x_asym3", load_config("op1", section="asym2", speed_m_s=0.5, speed_after_m_s=0.42))
    even = _evaluate("x_asym3", load_config("op1", section="asym2", speed_m_s=0.5, speed_after_m_s=None))
    assert uneven.f[0, 2] < even.f[0, 2] - 0.03  # 0.261 against 0.298 (m/s)


def test_category_1_levels_make_the_symmetric_pattern_pay_in_s1() -> None:
    """Table 4.3's a_min = 10, b_min = 6: x_sym (f1 6.6, f2 1.8 % of Ts) is too symmetric for them,
    x_asym1 (f1 18.9, f2 23.7) is not."""
    cat1 = load_config("op1", section="asym1", step_length_m=0.33, speed_m_s=0.45)
    assert _evaluate("x_sym", cat1).s[0, 0] > 0
    assert _evaluate("x_asym1", cat1).s[0, 0] == 0
    assert _evaluate("x_sym", load_config("op1", step_length_m=0.33, speed_m_s=0.45)).s[0, 0] == 0


def test_category_1_walkable_asks_for_an_asymmetric_end_posture_in_s1() -> None:
    """Ours (asym1_walkable): s1 also holds | |x+| - |x-| | (eq 3.17) >= 50 mm, so a plan that meets
    a_min, b_min with a symmetric end posture still pays. x_sym ends 17 mm off, x_asym1 65 mm, x_cat1 50."""
    cat1 = load_config("op1_walkable", section="asym1", step_length_m=0.27, speed_m_s=0.36)
    assert cat1.end_asym_min_m == 0.05
    levels_only = load_config("op1_walkable", section="asym1", step_length_m=0.27, speed_m_s=0.36,
                              end_asym_min_m=0.0)
    sym, sym_levels = _evaluate("x_sym", cat1), _evaluate("x_sym", levels_only)
    # x_sym ends 33 mm short of the level: s1 grows by 33 (mm), the level is its only change.
    assert sym.s[0, 0] - sym_levels.s[0, 0] == pytest.approx(1000.0 * (0.05 - 0.017), abs=1.0)
    assert _evaluate("x_asym1", cat1).s[0, 0] == _evaluate("x_asym1", levels_only).s[0, 0]
    assert load_config("op1", section="asym1").end_asym_min_m == 0.0  # table 4.3 itself has no such level


def test_only_op1_takes_a_fourth_weight() -> None:
    with pytest.raises(ValueError, match="3 weights"):
        FitnessConfig(objective="op2", w=(1.0, 1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="or 4"):
        FitnessConfig(objective="op1", w=(1.0, 1.0))

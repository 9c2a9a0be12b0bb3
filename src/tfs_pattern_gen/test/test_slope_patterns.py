"""Shipped slope patterns (thesis 4.6, tables 4.5 / 4.6) meet their targets in the planned motion."""

from __future__ import annotations

import math

import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_pattern_gen.core.fitness import evaluate, load_config
from tfs_pattern_gen.core.pattern_file import load_pattern

CASES = {  # name: (slope deg, step length m, speed m/s, weights section)
    "slope_up10": (10.0, 0.26, 0.27, "op2"),
    "slope_down10": (-10.0, 0.35, 0.6, "op2_down"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_slope_pattern_meets_targets(name: str) -> None:
    deg, length, speed, section = CASES[name]
    pf = load_pattern(name)
    assert pf.slope_rad == pytest.approx(math.radians(deg))
    meta = pf.meta
    assert meta["objective"] == "op2_walkable" and meta["target_step_length_m"] == length
    assert meta["target_speed_m_s"] == speed
    assert "tfs optimize" in meta["command"] and "--seed" in meta["command"]
    cfg = load_config("op2_walkable", section=section, step_length_m=length, speed_m_s=speed)
    assert tuple(meta["weights_w"]) == cfg.w and tuple(meta["weights_p"]) == cfg.p
    res = evaluate(pf.pattern.chromosome, pf.pattern.omega_h_rad_s, load_robot("nusbip"), pf.slope_rad, cfg)
    assert res.penalty[0] == 0.0
    assert abs(res.step_length_m[0] - length) <= 0.01
    assert abs(res.touchdown_error_s[0]) <= 0.01
    assert res.fitness[0] == pytest.approx(meta["fitness"], abs=0.5)  # chromosome stored to 1e-6

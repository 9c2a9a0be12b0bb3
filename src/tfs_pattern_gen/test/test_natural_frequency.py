"""Natural stride frequency estimate (thesis 4.2) and its use by ``tfs optimize``."""

from __future__ import annotations

import argparse
import json
import math

import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_pattern_gen.cli import optimize_cmd
from tfs_pattern_gen.core.natural_frequency import estimate_natural_frequency

ROBOT = load_robot("nusbip")


def test_nusbip_natural_step_period_near_thesis() -> None:
    est = estimate_natural_frequency(ROBOT, 0.33)
    assert est.natural_step_period_s == pytest.approx(0.77, abs=0.04)  # reading notes: about 0.77 s
    assert est.omega_h_rad_s == pytest.approx(math.pi / est.natural_step_period_s)
    assert est.cg_height_m == pytest.approx(0.548, abs=0.005)
    # Falling time ~ tau asinh(L0 / (2 v tau)): the same order as the pendulum constant, push-dependent.
    assert est.natural_step_period_s > 2 * est.pendulum_time_constant_s
    assert estimate_natural_frequency(ROBOT, 0.33, push_speed_m_s=0.1).natural_step_period_s < est.natural_step_period_s


def test_optimize_without_omega_uses_natural_frequency(tmp_path) -> None:
    parser = argparse.ArgumentParser()
    optimize_cmd.register(parser.add_subparsers())
    args = parser.parse_args(["optimize", "--robot", "nusbip", "--terrain", "flat", "--objective", "op1",
                              "--step-length", "0.33", "--speed", "0.45", "--pop", "12", "--gens", "2",
                              "--out", str(tmp_path / "p.yaml"), "--json", str(tmp_path / "run.json")])
    assert args.func(args) == 0
    run = json.loads((tmp_path / "run.json").read_text())
    est = estimate_natural_frequency(ROBOT, 0.33)
    assert run["omega_h_rad_s"] == pytest.approx(est.omega_h_rad_s)
    assert run["natural_step_period_s"] == pytest.approx(est.natural_step_period_s)
    assert run["omega_h_source"].startswith("natural")

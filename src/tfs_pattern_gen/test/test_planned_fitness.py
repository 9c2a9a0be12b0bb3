"""Planned motion (eqs 3.15, 4.1), fitness (3.12-3.27), pattern files and the optimize CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.robot import load_robot
from tfs_pattern_gen.core.fitness import evaluate, load_bounds, load_config
from tfs_pattern_gen.core.pattern_file import load_pattern, pattern_from_dict
from tfs_pattern_gen.core.planned_motion import plan_step

X_SYM = load_pattern("x_sym").pattern.chromosome
ROBOT = load_robot("nusbip")


def test_x_sym_planned_step() -> None:
    p = plan_step(X_SYM, 4.36, ROBOT)
    assert p.step_length_m[0] == pytest.approx(0.301, abs=1e-3)
    assert abs(p.touchdown_error_s[0]) < 0.005  # t_d ~ t2, as fig. 4.6(b) shows
    assert p.swing_height[0].max() == pytest.approx(0.042, abs=1e-3)
    i = p.in_step
    assert p.cg_pos[0, 0, 0] < 0 < p.cg_pos[0, 0, np.flatnonzero(i)[-1]]  # CG passes over the ankle
    # ZMP leaves the foot-print [-0.1, 0.15] but its mean is near the centre (section 4.2)
    assert p.zmp_x[0, i].min() < -0.1 and p.zmp_x[0, i].max() > 0.15
    assert abs(p.zmp_x[0, i].mean() - p.foot_center_x) < 0.02


def test_ankle_torque_equals_zmp_moment_for_static_pose() -> None:
    # Frozen pattern (no motion): tau_13 = m g x_G over the carried links, ZMP = CG x (eqs 3.15, 4.1).
    x = X_SYM.copy()
    x[:15] = 0.0
    x[15] = 0.1
    p = plan_step(x, 4.36, ROBOT)
    m = np.array([12, 6, 5, 6, 5, 1, 1.0])
    xg = p.com_pos[0, :, 0, 0]
    assert p.ankle_torque[0, 0] == pytest.approx(9.81 * (m[:6] * xg[:6]).sum())
    assert p.zmp_x[0, 0] == pytest.approx(p.cg_pos[0, 0, 0])


def test_accelerations_match_finite_differences() -> None:
    p = plan_step(X_SYM, 4.36, ROBOT, n_samples=4000, extend=0.0)
    pos = p.com_pos[0]
    acc_fd = (pos[..., 2:] - 2 * pos[..., 1:-1] + pos[..., :-2]) / p.dt**2
    inner = slice(50, -50)
    close = np.isclose(p.com_acc[0][..., 1:-1][..., inner], acc_fd[..., inner], atol=2e-2)
    # all but the few samples at the knee-lock instants (acceleration steps there)
    assert close.all(axis=(0, 1)).mean() > 0.995
    vel_fd = np.gradient(p.cg_pos[0], p.dt, axis=-1)
    # the TFS knee velocity steps at the lock instants (eq 3.11 humps end with a slope)
    assert np.isclose(p.cg_vel[0][:, inner], vel_fd[:, inner], atol=1e-3).all(axis=0).mean() > 0.995


def test_population_matches_single() -> None:
    pop = np.stack([X_SYM, X_SYM * 1.05])
    pop[1, 17:] = X_SYM[17:]
    cfg = load_config("op1", step_length_m=0.33, speed_m_s=0.45)
    both = evaluate(pop, 4.36, ROBOT, 0.0, cfg)
    one = evaluate(pop[1], 4.36, ROBOT, 0.0, cfg)
    assert both.fitness[1] == pytest.approx(one.fitness[0])
    assert both.fitness.shape == (2,)


def test_fitness_rules() -> None:
    cfg = load_config("op1", step_length_m=0.301, speed_m_s=0.45)
    res = evaluate(X_SYM, 4.36, ROBOT, 0.0, cfg)
    assert res.fitness[0] == pytest.approx(cfg.c_max - res.objective[0] - res.penalty[0])  # eq 3.27
    assert res.s[0, 3] == 0.0 and res.s[0, 4] == 0.0  # step length and touch-down within tolerance
    still = X_SYM.copy()
    still[10:15] = 0.0  # sum |C_i| = 0: standing still
    assert evaluate(still, 4.36, ROBOT, 0.0, cfg).fitness[0] == 0.0
    far = load_config("op1", step_length_m=0.40, speed_m_s=0.45)
    assert evaluate(X_SYM, 4.36, ROBOT, 0.0, far).s[0, 3] > 0
    op2 = evaluate(X_SYM, 4.36, ROBOT, 0.0, load_config("op2", step_length_m=0.30, speed_m_s=0.45))
    assert op2.s[0, 0] == 0.0  # eq 3.21: mean ZMP inside the foot-print
    assert load_config("op2", section="op2_down").p == (15, 80, 20, 30, 800)  # table 4.6


def test_bounds_contain_x_sym() -> None:
    b = load_bounds("op1", 4.36)
    assert np.all(X_SYM >= b.lower) and np.all(X_SYM <= b.upper)


def test_pattern_files() -> None:
    hoap = load_pattern("x_hoap_sagittal")
    assert hoap.pattern.chromosome[0] == pytest.approx(0.2336)
    assert load_pattern("x_sym").meta["source"] == "thesis eq 4.5"
    with pytest.raises(ConfigError) as err:
        pattern_from_dict({"chromosome": [0.0] * 18, "omega_h_rad_s": 4.0}, "f.yaml")
    assert err.value.field == "chromosome"
    with pytest.raises(ConfigError):
        pattern_from_dict({"chromosome": list(X_SYM), "omega_h_rad_s": -1}, "f.yaml")
    with pytest.raises(ConfigError):
        load_pattern("no_such_pattern")


def test_optimize_cli_small(tmp_path) -> None:
    import argparse

    from tfs_pattern_gen.cli import optimize_cmd

    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers()
    optimize_cmd.register(sub)
    out = tmp_path / "p.yaml"
    args = parser.parse_args(["optimize", "--robot", "nusbip", "--terrain", "flat", "--objective", "op1",
                              "--step-length", "0.33", "--speed", "0.45", "--omega-h", "4.36",
                              "--optimizer", "ga", "--pop", "20", "--gens", "3", "--seed", "1", "--out", str(out),
                              "--json", str(tmp_path / "run.json")])
    assert args.func(args) == 0
    run = json.loads((tmp_path / "run.json").read_text())
    assert set(run) >= {"fitness", "penalty", "step_length_m", "touchdown_error_s", "evaluations", "wall_time_s"}
    assert run["evaluations"] == 80
    assert out.with_suffix(".png").exists()
    assert load_pattern(out).pattern.omega_h_rad_s == 4.36

"""GAOFSF in 3D (thesis 6.2, table 6.1): the frontal plan, f4 (eq 3.19), the 24-gene chromosome, the CLI."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_pattern_gen.core.fitness import evaluate, evaluate_plan, load_config
from tfs_pattern_gen.core.fitness_3d import (
    GENE_NAMES_3D,
    N_GENES_3D,
    evaluate_3d,
    frontal_objective,
    load_bounds_3d,
    load_config_3d,
    objective_3d,
    plan_3d,
    scaled_to_robot_3d,
)
from tfs_pattern_gen.core.frontal import FrontalPattern
from tfs_pattern_gen.core.optimise import PatternProblem, optimise_pattern, pattern_record
from tfs_pattern_gen.core.pattern_file import load_pattern, save_pattern
from tfs_pattern_gen.core.planned_frontal import plan_frontal, roll_reference
from tfs_pattern_gen.core.planned_motion import G, plan_step

HOAP = load_robot("hoap1")
REPO = Path(__file__).resolve().parents[3]
TFS = Path(sys.executable).parent / "tfs"


def _x_hoap() -> np.ndarray:
    pf = load_pattern("x_hoap")
    assert pf.frontal is not None
    return np.concatenate([pf.frontal.d, pf.pattern.chromosome])


def _masses(robot) -> np.ndarray:  # type: ignore[no-untyped-def]
    return np.array([robot.trunk.mass_kg, robot.thigh.mass_kg, robot.shank.mass_kg, robot.thigh.mass_kg,
                     robot.shank.mass_kg, robot.foot.mass_kg, robot.foot.mass_kg])


def test_roll_reference_is_frontal_pattern_with_its_second_rate() -> None:
    ts = np.pi / 3.2
    s = np.linspace(0.0, ts, 401)
    d = np.array([0.2298, -0.0002, -0.0042, 0.0003, 0.0001])
    for pattern in (FrontalPattern(tuple(d), 0.8, 0.02), FrontalPattern(tuple(d), halves=(0.15, 0.675, 0.003))):
        q, qd, qdd = roll_reference(d, s, ts, pattern.r, pattern.c, pattern.halves)
        ref_q, ref_qd = pattern.sample(s, ts)
        assert np.allclose(q[0], ref_q, atol=1e-12) and np.allclose(qd[0], ref_qd, atol=1e-12)
        half = s.size // 2  # eq 6.11's second rate jumps at T/2: compare each half on its own
        for part in (slice(2, half - 2), slice(half + 3, -2)):
            assert np.allclose(np.gradient(qd[0], s)[part], qdd[0, part], atol=1e-3)


def test_f4_is_zero_with_the_lateral_cg_over_the_ankle_and_grows_with_the_roll() -> None:
    # Hip axes together: with no roll every carried link sits over the stance ankle.
    narrow = replace(HOAP, hip_spacing_m=0.0)
    x = np.tile(_x_hoap(), (5, 1))
    x[:, 0] = [0.0, 0.02, 0.05, 0.1, 0.2]  # D1
    x[:, 1:5] = 0.0
    cfg = load_config_3d("op2", step_length_m=0.095, speed_m_s=0.097)
    plan, fr = plan_3d(x, 3.2, narrow, 0.0, cfg.sagittal.n_samples, cfg.sagittal.extend)
    f4 = frontal_objective(plan, fr, cfg.frontal)
    assert np.abs(fr.ankle_roll_torque[0]).max() < 1e-12 and f4[0] < 1e-12
    assert np.abs(fr.zmp_y[0]).max() < 1e-12 and np.abs(fr.cg_y[0]).max() < 1e-12
    assert np.all(np.diff(f4) > 0), f4
    # On the real robot the sway toward the stance foot is what relieves the ankle (eq 6.8's purpose).
    real = evaluate_3d(x, 3.2, HOAP, 0.0, cfg).f[:, 3]
    assert real[4] < 0.5 * real[0]


def test_no_roll_torque_is_the_lateral_cg_offset_under_gravity() -> None:
    x = _x_hoap()
    x[:5] = 0.0
    plan, fr = plan_3d(x, 3.2, HOAP)
    w = HOAP.hip_spacing_m
    assert np.allclose(fr.swing_ankle_y, -w)
    m = _masses(HOAP)[:6, None]
    expected = (m * fr.com_y[0, :6] * (G + plan.com_acc[0, :6, 1])).sum(axis=0)  # y'' = 0 without roll
    assert np.allclose(fr.ankle_roll_torque[0], expected)
    lateral = np.array([-w / 2, 0, 0, -w, -w, -w, 0]) @ _masses(HOAP) / _masses(HOAP).sum()
    assert np.allclose(fr.cg_y, lateral)


def test_roll_torque_is_the_rate_of_angular_momentum_about_the_ankle() -> None:
    """tau_ar (eq 3.15's roll twin) against d/dt of the carried links' angular momentum about the
    stance ankle's roll axis, minus gravity's moment, by finite differences of the positions."""
    x = _x_hoap()
    plan = plan_step(x[5:], 3.2, HOAP, 0.0, 4000, 0.3)
    roll = roll_reference(x[:5], plan.s, plan.step_period_s)
    fr = plan_frontal(plan, roll, HOAP)
    dt = plan.dt
    m = _masses(HOAP)[:6, None]
    y, z = fr.com_y[0, :6], fr.com_z[0, :6]
    yd, zd = np.gradient(y, dt, axis=1), np.gradient(z, dt, axis=1)
    assert HOAP.frontal is not None
    inertia = HOAP.frontal.inertia
    i_roll = np.array([0, inertia["thigh"].roll_kg_m2, inertia["shank"].roll_kg_m2, inertia["thigh"].roll_kg_m2,
                       inertia["shank"].roll_kg_m2, 0])[:, None]
    ang_mom = (m * (y * zd - z * yd) - i_roll * roll[1][0]).sum(axis=0)
    tau = np.gradient(ang_mom, dt) + (m * G * y).sum(axis=0)
    step = plan.in_step & (plan.s > 0.01 * plan.step_period_s) & (plan.s < 0.99 * plan.step_period_s)
    err = np.abs(tau - fr.ankle_roll_torque[0])[step]
    assert np.percentile(err, 99) < 1e-3 * np.abs(fr.ankle_roll_torque[0]).max()


def test_sagittal_terms_are_the_planar_fitness_and_planar_values_unchanged() -> None:
    x = _x_hoap()
    cfg = load_config_3d("op2", step_length_m=0.095, speed_m_s=0.097)
    res = evaluate_3d(x, 3.2, HOAP, 0.0, cfg)
    planar = evaluate(x[5:], 3.2, HOAP, 0.0, cfg.sagittal)
    assert np.array_equal(res.f[:, :3], planar.f) and np.array_equal(res.s, planar.s)
    assert cfg.w == (50.0, 5.0, 10.0, 100.0) and cfg.p == (15.0, 80.0, 20.0, 30.0, 800.0)  # table 6.1
    assert res.fitness[0] == pytest.approx(1400.0 - res.objective[0] - res.penalty[0])
    assert res.objective[0] == pytest.approx(planar.objective[0] + 100.0 * res.f[0, 3])
    # The planar fitness as before the 3D work: x_sym scores 1314.26 (tfs optimize --evaluate x_sym).
    nusbip = load_robot("nusbip")
    x_sym = load_pattern("x_sym").pattern.chromosome
    op1 = load_config("op1", step_length_m=0.33, speed_m_s=0.45)
    assert evaluate(x_sym, 4.36, nusbip, 0.0, op1).fitness[0] == pytest.approx(1314.2607311670245, abs=1e-9)
    plan = plan_step(np.atleast_2d(x_sym), 4.36, nusbip, 0.0, op1.n_samples, op1.extend)
    assert evaluate_plan(plan, np.atleast_2d(x_sym), 4.36, 0.0, op1).fitness[0] == pytest.approx(1314.2607311670245)
    # --weights op2_3d on a planar robot still reads table 6.1's sagittal weights only.
    assert load_config("op2", section="op2_3d").w == (50.0, 5.0, 10.0)


def test_thesis_x_hoap_keeps_the_frontal_zmp_on_the_sole() -> None:
    cfg = load_config_3d("op2", step_length_m=0.095, speed_m_s=0.097)
    res = evaluate_3d(_x_hoap(), 3.2, HOAP, 0.0, cfg)
    assert np.all(res.frontal_feasibility == 0.0)  # f_zmp_y, f_lat_switch
    b = load_bounds_3d("op2_3d", 3.2)
    assert np.all(_x_hoap() >= b.lower) and np.all(_x_hoap() <= b.upper)


def test_f4_readings_and_its_scaling_to_the_robot() -> None:
    cfg = load_config_3d("op2", step_length_m=0.095, speed_m_s=0.097)
    plan, fr = plan_3d(_x_hoap(), 3.2, HOAP)
    absolute = frontal_objective(plan, fr, cfg.frontal)[0]
    signed = frontal_objective(plan, fr, replace(cfg.frontal, f4_signed=True))[0]
    assert 0 < signed < absolute  # |int tau dt| <= int |tau| dt; x_HOAP's torque changes sign
    assert scaled_to_robot_3d(cfg, HOAP).frontal.f4_unit == 1.0  # table 6.1 is HOAP-I's
    nusbip3d = load_robot("nusbip3d")
    k = 6.0 * 0.078 / (nusbip3d.total_mass_kg() * nusbip3d.hip_spacing_m)  # 36 kg, 0.16-0.2 m: 0.065-0.08
    assert scaled_to_robot_3d(cfg, nusbip3d).frontal.f4_unit == pytest.approx(k)


def test_objective_mapping() -> None:
    assert objective_3d("op2") == "op2_3d" and objective_3d("op2_walkable") == "op2_3d_walkable"
    with pytest.raises(ValueError, match="no frontal term"):
        objective_3d("op1")


def test_24_gene_chromosome_round_trips(tmp_path: Path) -> None:
    problem = PatternProblem("op2_3d", 0.095, 0.097, 3.2)
    run = optimise_pattern(HOAP, problem, "ga", pop_size=12, generations=2, seed=0)
    assert run.chromosome.shape == (N_GENES_3D,)
    record = pattern_record(run, problem, "p3d", "hoap1", "flat", "test", "tfs optimize ...")
    assert record["genes"] == list(GENE_NAMES_3D) and set(record["f"]) == {"f1", "f2", "f3", "f4"}
    path = tmp_path / "p3d.yaml"
    save_pattern(path, record)
    pf = load_pattern(path)
    assert pf.is_3d and pf.frontal is not None
    back = np.concatenate([pf.frontal.d, pf.pattern.chromosome])
    assert np.array_equal(back, np.round(run.chromosome, 6))  # pattern_record keeps 6 decimals
    cfg = problem.config_3d(HOAP)
    again = evaluate_3d(back, 3.2, HOAP, 0.0, cfg)
    assert again.fitness[0] == evaluate_3d(np.round(run.chromosome, 6), 3.2, HOAP, 0.0, cfg).fitness[0]
    assert record["fitness"] == run.best.fitness[0]


def _tfs(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(TFS), *args], capture_output=True, text=True, timeout=120, cwd=REPO)


@pytest.mark.parametrize("args", [
    ("optimize", "--robot", "hoap1", "--terrain", "flat", "--objective", "op1", "--step-length", "0.095",
     "--speed", "0.097", "--out", "never.yaml"),
    ("optimize", "--robot", "nusbip", "--terrain", "flat", "--objective", "op2_3d", "--step-length", "0.33",
     "--speed", "0.45", "--out", "never.yaml"),
    ("optimize", "--evaluate", "x_hoap", "--robot", "nusbip"),
    ("optimize", "--evaluate", "x_sym", "--robot", "hoap1"),
    ("optimize", "--evaluate", "x_hoap", "--robot", "hoap1", "--weights", "op2_down"),
])
def test_cli_refuses_mismatched_robot_and_objective(args: tuple[str, ...]) -> None:
    run = _tfs(*args)
    assert run.returncode == 2, run.stderr
    assert run.stderr.startswith("tfs: error: ") and run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
    assert not (REPO / "never.yaml").exists()


def test_cli_optimises_and_evaluates_a_3d_pattern(tmp_path: Path) -> None:
    out = tmp_path / "h.yaml"
    run = _tfs("optimize", "--robot", "hoap1", "--terrain", "flat", "--objective", "op2", "--step-length", "0.095",
               "--speed", "0.097", "--omega-h", "3.2", "--optimizer", "ga", "--pop", "10", "--gens", "2",
               "--out", str(out))
    assert run.returncode == 0, run.stderr
    pf = load_pattern(out)
    assert pf.is_3d and len(pf.meta["genes"]) == N_GENES_3D and pf.meta["objective"] == "op2_3d"
    js = tmp_path / "x_hoap.json"
    run = _tfs("optimize", "--evaluate", "x_hoap", "--robot", "hoap1", "--json", str(js))
    assert run.returncode == 0, run.stderr
    assert "f4" in run.stdout and "own planned step length" in run.stdout
    data = json.loads(js.read_text())
    assert data["fitness"] == pytest.approx(1400.0 - data["objective_value"] - data["penalty"])
    assert data["terms"]["f4"]["weight"] == 100.0 and data["terms"]["f4"]["value"] > 0


@pytest.mark.parametrize(("name", "robot", "objective", "fitness"), [
    ("hoap1_op2", "hoap1", "op2", 1358.51),
    ("hoap1_op2_walkable", "hoap1", "op2_walkable", 1221.30),
    ("nusbip3d_op2", "nusbip3d", "op2", 1360.56),  # with hip_spacing_m 0.2, as optimised
])
def test_shipped_3d_patterns_meet_their_targets(name: str, robot: str, objective: str, fitness: float) -> None:
    """Penalty 0 (targets met, every s_i and feasibility term 0); the fitness within 30 points of the
    figure in the file's comment (robot files get retuned: nusbip3d's hip spacing 0.2 -> 0.16 m costs
    nusbip3d_op2 22 points of f4)."""
    pf = load_pattern(name)
    assert pf.is_3d and pf.frontal is not None and pf.meta["robot"] == robot
    spec = load_robot(robot)
    problem = PatternProblem(objective_3d(objective), pf.meta["target_step_length_m"], pf.meta["target_speed_m_s"],
                             pf.pattern.omega_h_rad_s)
    res = evaluate_3d(np.concatenate([pf.frontal.d, pf.pattern.chromosome]), pf.pattern.omega_h_rad_s, spec, 0.0,
                      problem.config_3d(spec))
    assert res.penalty[0] == 0.0 and res.fitness[0] == pytest.approx(fitness, abs=30.0)

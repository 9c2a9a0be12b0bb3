"""Natural stride frequency (thesis 4.2; core/natural_frequency.py) and its use by ``tfs optimize``."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math

import mujoco
import numpy as np
import pytest

from mujoco_bridge.core.mjcf import build_mjcf
from mujoco_bridge.core.robot import RobotSpec, load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_pattern_gen.cli import optimize_cmd
from tfs_pattern_gen.core.natural_frequency import amplitude_sensitivity, estimate_natural_frequency

ROBOT = load_robot("nusbip")


def _longer_legs(robot: RobotSpec, factor: float) -> RobotSpec:
    def link(spec):  # type: ignore[no-untyped-def]
        length = spec.length_m * factor
        return dataclasses.replace(spec, length_m=length, com_offset_m=length / 2,
                                   inertia_kg_m2=spec.mass_kg * length**2 / 12)
    return dataclasses.replace(robot, thigh=link(robot.thigh), shank=link(robot.shank))


def _mujoco_half_swing(robot: RobotSpec, theta0: float) -> float:
    """Time the rigid right leg of the generated MJCF takes to swing from -theta0 to +theta0."""
    xml = build_mjcf(robot, parse_terrain("flat"), timestep_s=0.0002)
    locks = "".join(f'<joint joint1="{j}" solref="0.0004 1"/>'
                    for j in ("root_x", "root_z", "root_pitch", "right_knee", "right_ankle"))
    model = mujoco.MjModel.from_xml_string(xml.replace("</mujoco>", f"<equality>{locks}</equality></mujoco>", 1))
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    model.dof_damping[:] = 0.0
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    hip = model.joint("right_hip").qposadr[0]
    data.qpos[hip] = theta0  # thigh back (hip positive = extension)
    prev = data.qpos[hip]
    while data.time < 3.0:
        mujoco.mj_step(model, data)
        q = data.qpos[hip]
        if q <= -theta0 or q > prev:  # reached the far side (or turned back just before it)
            return float(data.time)
        prev = q
    raise AssertionError("the leg never swung through")


def test_nusbip_estimate_beside_the_thesis() -> None:
    est = estimate_natural_frequency(ROBOT, 0.33)
    # Thesis: 0.77 s (1.2987 Hz, section 4.2), used omega_h 4.36 rad/s (0.72 s); this method 0.67 s.
    assert est.natural_step_period_s == pytest.approx(0.671, abs=0.005)
    assert est.omega_h_rad_s == pytest.approx(math.pi / est.natural_step_period_s)
    assert est.leg_mass_kg == pytest.approx(12.0)
    # Half the full pendulum period, a little longer than the linear one at this amplitude.
    assert 0.5 * est.small_swing_period_s < est.natural_step_period_s < 0.51 * est.small_swing_period_s


@pytest.mark.parametrize("factor", [1.0, 1.25])
def test_estimate_moves_at_most_5_percent_when_its_constant_is_halved_or_doubled(factor: float) -> None:
    robot = _longer_legs(ROBOT, factor) if factor != 1.0 else ROBOT
    step = 0.33 * factor
    base = estimate_natural_frequency(robot, step).natural_step_period_s
    for k in (0.5, 2.0):
        moved = estimate_natural_frequency(robot, step, amplitude_scale=k).natural_step_period_s
        assert abs(moved / base - 1.0) <= 0.05
    assert amplitude_sensitivity(robot, step) <= 0.05


def test_longer_legs_swing_slower() -> None:
    assert (estimate_natural_frequency(_longer_legs(ROBOT, 1.25), 0.4125).natural_step_period_s
            > estimate_natural_frequency(ROBOT, 0.33).natural_step_period_s)


def test_analytic_pendulum_matches_the_generated_mjcf() -> None:
    est = estimate_natural_frequency(ROBOT, 0.33)
    t = _mujoco_half_swing(ROBOT, est.amplitude_rad)
    assert t == pytest.approx(est.natural_step_period_s, rel=0.01)
    assert np.isfinite(t)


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

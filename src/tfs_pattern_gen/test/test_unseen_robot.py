"""Generality (thesis 1.5 / 4.x): the optimize command on a robot it was never tuned for.

nusbip.yaml copied with other masses and lengths (thigh/shank 0.35 m, trunk
15 kg, heavier legs); the same ``tfs optimize`` command as for NUSBIP-I
(op1_walkable, flat, 0.33 m at 0.45 m/s, omega_h 4.36) must find a pattern with
penalty 0 that meets the step-length and touch-down targets, with
the full 150 x 250 budget (about 10 s).
"""

from __future__ import annotations

import argparse
import json

import yaml

from mujoco_bridge.core.robot import ROBOTS_DIR, load_robot
from tfs_pattern_gen.cli import optimize_cmd
from tfs_pattern_gen.core.natural_frequency import estimate_natural_frequency


def write_unseen_robot(tmp_path):
    data = yaml.safe_load((ROBOTS_DIR / "nusbip.yaml").read_text(encoding="utf-8"))
    data["name"] = "unseen"
    data["trunk"].update(mass_kg=15.0, inertia_kg_m2=1.2)
    for link, mass in (("thigh", 7.0), ("shank", 4.0)):
        data[link].update(mass_kg=mass, length_m=0.35, com_offset_m=0.16,
                          inertia_kg_m2=round(mass * 0.35**2 / 12, 5))
    data["foot"].update(mass_kg=1.5)
    path = tmp_path / "unseen.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def test_optimize_unseen_robot_penalty_zero(tmp_path) -> None:
    robot_file = write_unseen_robot(tmp_path)
    robot = load_robot(str(robot_file))
    assert robot.thigh.length_m == 0.35 and robot.trunk.mass_kg == 15.0
    parser = argparse.ArgumentParser()
    optimize_cmd.register(parser.add_subparsers())
    out = tmp_path / "unseen_pattern.yaml"
    args = parser.parse_args([
        "optimize", "--robot", str(robot_file), "--terrain", "flat", "--objective", "op1_walkable",
        "--step-length", "0.33", "--speed", "0.45", "--omega-h", "4.36",
        "--seed", "1", "--out", str(out), "--json", str(tmp_path / "run.json"),
    ])
    assert args.func(args) == 0
    run = json.loads((tmp_path / "run.json").read_text())
    assert run["penalty"] == 0.0
    assert abs(run["step_length_m"] - 0.33) <= 0.005 * 0.7 / 0.6 + 1e-9  # the tolerance scales with the leg
    assert abs(run["touchdown_error_s"]) <= 0.005 + 1e-9
    # Longer legs, lower natural frequency than NUSBIP-I.
    assert estimate_natural_frequency(robot, 0.33).omega_h_rad_s < estimate_natural_frequency(
        load_robot("nusbip"), 0.33).omega_h_rad_s

"""A robot file the project has never seen: the optimiser makes its pattern, the gain rule its gains,
and it walks 30 s (issue 4 acceptance)."""

from __future__ import annotations

import json
from pathlib import Path

import yaml
from graph_harness import REPO, tfs


def _unseen_robot(path: Path) -> Path:
    data = yaml.safe_load((REPO / "src/mujoco_bridge/mujoco_bridge/robots/nusbip.yaml").read_text())
    data["name"] = "unseen"
    data["trunk"].update(mass_kg=15.0, inertia_kg_m2=1.2)
    # Longer uniform legs: CoM mid-link, inertia m l^2 / 12 as in table 4.1.
    for link in ("thigh", "shank"):
        m = data[link]["mass_kg"]
        data[link].update(length_m=0.35, com_offset_m=0.175, inertia_kg_m2=round(m * 0.35**2 / 12, 5))
    data.pop("gains", None)  # no gains: the rule derives them
    robot = path / "unseen.yaml"
    robot.write_text(yaml.safe_dump(data))
    return robot


def test_unseen_robot_walks_30_s_on_its_own_pattern_and_derived_gains(tmp_path: Path) -> None:
    robot = _unseen_robot(tmp_path)
    pattern = tmp_path / "unseen_op1.yaml"
    opt = tfs("optimize", "--robot", str(robot), "--terrain", "flat", "--objective", "op1_walkable",
              "--step-length", "0.33", "--speed", "0.45", "--seed", "1", "--out", str(pattern),
              "--json", str(tmp_path / "opt.json"),
              timeout_s=300)
    assert opt.returncode == 0, opt.stderr[-2000:]
    assert json.loads((tmp_path / "opt.json").read_text())["penalty"] == 0.0
    walk = tfs("walk", "--robot", str(robot), "--pattern", str(pattern), "--v0", "0.8", "--duration", "30",
               "--bag", str(tmp_path / "bag"), "--json", str(tmp_path / "walk.json"), timeout_s=300)
    summary = json.loads((tmp_path / "walk.json").read_text())
    assert walk.returncode == 0 and not summary["fell"], walk.stdout[-2000:]
    assert summary["steps"] >= 25 and summary["mean_speed_mps"] > 0.1

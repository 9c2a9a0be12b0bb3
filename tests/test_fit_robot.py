"""``tfs fit`` through the entry point: a robot the project has never seen walks from its file alone;
impossible robot files and robots that cannot be made to walk get clear answers (issue 11)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from graph_harness import REPO, tfs

NUSBIP = REPO / "src/mujoco_bridge/mujoco_bridge/robots/nusbip.yaml"


def _variant(path: Path, name: str, edit) -> Path:  # type: ignore[no-untyped-def]
    data = yaml.safe_load(NUSBIP.read_text())
    data["name"] = name
    edit(data)
    out = path / f"{name}.yaml"
    out.write_text(yaml.safe_dump(data))
    return out


def _unseen(data: dict) -> None:
    data["trunk"].update(mass_kg=15.0, inertia_kg_m2=1.2)
    for link in ("thigh", "shank"):  # longer uniform legs: CoM mid-link, inertia m l^2 / 12 as in table 4.1
        m = data[link]["mass_kg"]
        data[link].update(length_m=0.35, com_offset_m=0.175, inertia_kg_m2=round(m * 0.35**2 / 12, 5))


@pytest.mark.timeout(1500)  # a whole fit (about 5-9 min here alone) and a 30 s walk; the global limit is 600 s
def test_unseen_robot_fits_and_walks_30_s_from_the_reported_v0(tmp_path: Path) -> None:
    robot = _variant(tmp_path, "unseen", _unseen)
    out, report = tmp_path / "fit", tmp_path / "fit.json"
    fit = tfs("fit", str(robot), "--out", str(out), "--json", str(report), timeout_s=1300)
    assert fit.returncode == 0, fit.stdout[-3000:] + fit.stderr[-2000:]
    rep = json.loads(report.read_text())
    assert set(rep) >= {"robot_file", "pattern_file", "omega_h_rad_s", "v0_mps", "converging_v0_mps", "walk",
                        "gain_source", "wall_time_s"}
    assert rep["gain_source"] in ("rule", "search")
    lo, hi = rep["converging_v0_mps"]
    assert lo <= rep["v0_mps"] - 0.15 and rep["v0_mps"] + 0.15 <= hi
    fitted = yaml.safe_load(Path(rep["robot_file"]).read_text())
    assert fitted["gains_source"] == rep["gain_source"] and len(fitted["gains"]) == 12
    walk = tfs("walk", "--robot", rep["robot_file"], "--pattern", rep["pattern_file"], "--v0", str(rep["v0_mps"]),
               "--duration", "30", "--mode", "inproc", "--bag", str(tmp_path / "bag"),
               "--json", str(tmp_path / "walk.json"), timeout_s=300)
    summary = json.loads((tmp_path / "walk.json").read_text())
    assert walk.returncode == 0 and not summary["fell"], walk.stdout[-2000:]
    assert summary["limit_cycle_period_steps"] == 1
    assert abs(summary["mean_speed_mps"] / rep["planned_speed_mps"] - 1.0) <= 0.3


@pytest.mark.parametrize(("field", "edit"), [
    ("thigh.mass_kg", lambda d: d["thigh"].update(mass_kg=0.0)),
    ("shank.length_m", lambda d: d["shank"].update(length_m=-0.3)),
    ("foot.toe_length_m", lambda d: d["foot"].update(toe_length_m=0.012, heel_length_m=0.012, com_offset_x_m=0.0)),
    ("joints.ankle.range_rad", lambda d: d["joints"]["ankle"].update(range_rad=[0.1, 0.9])),
])
def test_impossible_robot_file_is_one_line_naming_file_and_field(tmp_path: Path, field: str, edit) -> None:  # type: ignore[no-untyped-def]
    robot = _variant(tmp_path, "bad", edit)
    run = tfs("fit", str(robot), "--out", str(tmp_path / "fit"))
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and str(robot) in lines[0] and field in lines[0], run.stderr
    assert "Traceback" not in run.stderr


def test_robot_that_cannot_walk_gets_a_report_not_a_traceback(tmp_path: Path) -> None:
    def weak(data: dict) -> None:  # joints far too weak to carry the body
        for joint in data["joints"].values():
            joint["torque_limit_nm"] = 1.0
    robot = _variant(tmp_path, "weak", weak)
    run = tfs("fit", str(robot), "--out", str(tmp_path / "fit"), "--json", str(tmp_path / "fit.json"),
              "--candidates", "1", "--pop", "20", "--gens", "10", "--gain-budget-s", "1", timeout_s=600)
    assert run.returncode == 1, run.stdout[-2000:]
    assert "Traceback" not in run.stderr
    assert "could not make weak walk" in run.stderr and "candidate seed 0" in run.stdout  # what was tried
    rep = json.loads((tmp_path / "fit.json").read_text())
    assert rep["ok"] is False and rep["reason"] and rep["basin"]

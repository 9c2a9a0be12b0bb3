"""``tfs walk`` and ``tfs analyze`` print the same figures for the same bag, rounded to their precision,
and the Floquet multiplier only with its fit quality (through the ``tfs`` entry point)."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

BIN = Path(sys.executable).parent
RAW_FLOAT = re.compile(r"\d\.\d{5,}")  # more digits than any figure carries (core.figures: 4 decimals)


def _tfs(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(BIN / "tfs"), *args], capture_output=True, text=True, timeout=300)


def test_walk_and_analyze_agree_on_the_summary_figures(tmp_path: Path) -> None:
    bag = tmp_path / "walk"
    walk = _tfs("walk", "--duration", "15", "--bag", str(bag), "--json", str(tmp_path / "walk.json"))
    assert walk.returncode == 0, walk.stderr
    printed = dict(line.split(None, 1) for line in walk.stdout.splitlines() if re.match(r"^[a-z_0-9]+ {2,}", line))
    analyze = _tfs("analyze", str(bag), "--out", str(tmp_path / "out"), "--json", str(tmp_path / "analysis.json"))
    assert analyze.returncode == 0, analyze.stderr
    figures = dict(re.findall(r"(step_length_m|step_period_s|mean_speed_mps) ([-0-9.]+)", analyze.stdout))
    assert set(figures) == {"step_length_m", "step_period_s", "mean_speed_mps"}, analyze.stdout
    walk_json = json.loads((tmp_path / "walk.json").read_text())
    analysis_json = json.loads((tmp_path / "analysis.json").read_text())
    for key, text in figures.items():
        assert printed[key].strip() == text, key  # the same digits on both screens
        assert walk_json[key] == analysis_json[key] == float(text), key  # and in both JSONs
    assert walk_json["sim_time_s"] == analysis_json["sim_time_s"] == 15.0
    for out in (walk.stdout, analyze.stdout, (tmp_path / "out" / "report.md").read_text()):
        assert not RAW_FLOAT.search(out.replace(str(tmp_path), "")), RAW_FLOAT.search(out)
    # The multiplier comes with R^2 and the number of pairs, or is withheld with the reason.
    assert re.search(r"Floquet multiplier (-?[0-9.]+ \(R\^2 [0-9.]+ over \d+ pairs\)|withheld: .+)", analyze.stdout)
    if analysis_json["floquet_multiplier"] is None:
        assert analysis_json["floquet_withheld"] and analysis_json["return_map_fit_points"] >= 5
    else:
        assert analysis_json["floquet_fit_r2"] >= 0.8


def test_analyze_window_and_its_bad_values(tmp_path: Path) -> None:
    bag = tmp_path / "walk"
    assert _tfs("walk", "--duration", "4", "--bag", str(bag)).returncode == 0
    whole = _tfs("analyze", str(bag), "--out", str(tmp_path / "whole"))
    part = _tfs("analyze", str(bag), "--out", str(tmp_path / "part"), "--window", "1:2")
    assert whole.returncode == part.returncode == 0, whole.stderr + part.stderr
    from PIL import Image

    w, p = (Image.open(tmp_path / d / "stick.png").size for d in ("whole", "part"))
    assert w[0] > p[0]  # the whole run is wider than a second of it (one scale for the robot)
    bad = _tfs("analyze", str(bag), "--window", "2:1")
    assert bad.returncode == 2 and "T0 < T1" in bad.stderr and "Traceback" not in bad.stderr

"""``tfs zmp`` through the entry point: planned against limit-cycle ZMP across patterns (issue 17, thesis 4.4)."""

from __future__ import annotations

import json
from pathlib import Path

from graph_harness import tfs


def test_tfs_zmp_writes_the_correlations_and_the_plot(tmp_path: Path) -> None:
    run = tfs("zmp", "--patterns", "x_sym,x_asym1,x_cat2", "--duration", "12", "--out", str(tmp_path),
              timeout_s=300)
    assert run.returncode == 0, run.stderr[-2000:]
    result = json.loads((tmp_path / "zmp_correlation.json").read_text())
    assert [p["pattern"] for p in result["patterns"]] == ["x_sym", "x_asym1", "x_cat2"]
    assert all(p["steps_used"] == 10 and -1.0 <= p["r"] <= 1.0 for p in result["patterns"])
    # The thesis's claim (4.3.1): the walked ZMP's centre moves with the planned one.
    assert result["r_across_patterns"] > 0.5
    assert (tmp_path / "zmp_correlation.png").stat().st_size > 10_000
    assert "across patterns" in run.stdout


def test_tfs_zmp_names_an_unknown_pattern(tmp_path: Path) -> None:
    run = tfs("zmp", "--patterns", "no_such_pattern", "--out", str(tmp_path), timeout_s=60)
    assert run.returncode == 2 and "no_such_pattern" in run.stderr and "Traceback" not in run.stderr

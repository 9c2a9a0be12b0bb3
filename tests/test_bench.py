"""tfs bench --quick: every figure present and finite (a smoke test; speed goals are not asserted)."""

from __future__ import annotations

import json
import math
from pathlib import Path

from graph_harness import tfs

FIELDS = (
    "mujoco_steps_per_s", "inproc_rtf", "inproc_overhead_ratio", "graph_rtf", "graph_control_hz",
    "graph_late_commands", "recorder_overhead_ratio", "ga_evals_per_s", "ga_vectorised_speedup",
    "ga_full_run_s", "analyze_s_per_min",
)


def test_bench_quick_reports_every_field(tmp_path: Path) -> None:
    out = tmp_path / "bench.json"
    r = tfs("bench", "--quick", "--json", str(out), timeout_s=400)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    res = json.loads(out.read_text())
    for name in FIELDS:
        assert isinstance(res[name], int | float) and math.isfinite(res[name]), name
    assert res["graph_control_hz"] == 1000.0
    g = res["ga_vs_cmaes"]
    assert math.isfinite(g["ga_median_best_fitness"]) and math.isfinite(g["cmaes_median_best_fitness"])
    assert res["machine"]["cores"] >= 1 and res["machine"]["cpu"]
    assert "mujoco_steps_per_s" in r.stdout

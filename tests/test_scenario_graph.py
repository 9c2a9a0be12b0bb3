"""A scenario's time-tagged parameter changes, played in a graph run (tfs walk SCENARIO --mode graph)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from graph_harness import tfs

from tfs_controller.gait_summary import load_gait_arrays, touchdowns

SCENARIO = """
name: omega_steps
launch: walk.launch.yaml
pattern: x_sym
v0_mps: 0.8
duration_s: 12.0
parameter_changes:
  - {t_s: 4.0, node: /tfs_pattern_gen, name: omega_h_rad_s, value: 5.25}
  - {t_s: 8.0, node: /tfs_pattern_gen, name: omega_h_rad_s, value: 3.5}
"""


def test_graph_plays_the_scenario_changes_on_sim_time(tmp_path: Path) -> None:
    scenario = tmp_path / "omega_steps.yaml"
    scenario.write_text(SCENARIO)
    r = tfs("walk", str(scenario), "--mode", "graph", "--bag", str(tmp_path / "bag"),
            "--json", str(tmp_path / "s.json"), timeout_s=300)
    assert r.returncode == 0, r.stdout[-3000:]
    assert r.stdout.count("omega_h_rad_s") >= 2 and " set" in r.stdout, r.stdout[-3000:]
    assert not json.loads((tmp_path / "s.json").read_text())["fell"]
    a = load_gait_arrays(tmp_path / "bag")
    idx, _ = touchdowns(a.t_s, a.switches)
    t, periods = a.t_s[idx][1:], np.diff(a.t_s[idx])

    def median_between(t0: float, t1: float) -> float:
        return float(np.median(periods[(t > t0) & (t <= t1)]))

    base, fast, slow = median_between(1.0, 4.0), median_between(5.5, 8.0), median_between(9.5, 12.0)
    assert fast < 0.93 * base < 0.93 * slow, (base, fast, slow)  # pi/5.25 < pi/4.36 < pi/3.5

"""How a run ends before its duration, through the ``tfs`` entry point, in both modes (#16):
a fall ends a graph run at the tick it ends an in-process one, with the same summary; a
diverged simulation is a failure with its reason, never a hang; ``--timeout`` bounds the wall
time of a graph run."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs

FALL_PUSH = "2:2.4:-250"  # a backward shove x_sym does not survive


@pytest.mark.timeout(400)
def test_a_fall_ends_a_graph_run_with_the_in_process_summary(tmp_path: Path) -> None:
    docs = {}
    for mode in ("inproc", "graph"):
        out = tmp_path / f"{mode}.json"
        run = tfs("walk", "--push", FALL_PUSH, "--duration", "8", "--mode", mode, "--timeout", "150",
                  "--bag", str(tmp_path / mode), "--json", str(out), timeout_s=200)
        assert run.returncode == 1, run.stdout[-2000:] + run.stderr[-2000:]  # a fall is exit 1
        docs[mode] = json.loads(out.read_text())
    inproc, graph = docs["inproc"], docs["graph"]
    assert inproc["fell"] and graph["fell"]
    assert graph["sim_time_s"] < 3.0, "the graph ran on after the fall"
    for key in ("steps", "fall_time_s", "distance_m"):
        assert graph[key] == pytest.approx(inproc[key], abs=0.01), key


@pytest.mark.timeout(300)
@pytest.mark.parametrize("mode", ["inproc", "graph"])
def test_a_diverging_simulation_is_a_failure_with_its_reason(tmp_path: Path, mode: str) -> None:
    run = tfs("walk", "--v0", "2000", "--duration", "2", "--mode", mode, "--timeout", "120",
              "--bag", str(tmp_path / "bag"), timeout_s=200)
    assert run.returncode == 1
    assert "Traceback" not in run.stderr
    last = run.stderr.strip().splitlines()[-1]
    assert last.startswith("tfs walk: simulation diverged at ") and "mjWARN_BADQACC" in last, last


@pytest.mark.timeout(120)
def test_timeout_bounds_a_graph_run(tmp_path: Path) -> None:
    run = tfs("walk", "--duration", "600", "--mode", "graph", "--timeout", "15", "--bag", str(tmp_path / "bag"),
              timeout_s=90)
    assert run.returncode == 1
    assert "graph timed out after 15 s wall time" in run.stderr.strip().splitlines()[-1]

"""`tfs launch --compose`: the walking graph with bridge and controller in one process walks."""

from __future__ import annotations

from graph_harness import tfs


def test_the_composed_graph_walks_its_duration() -> None:
    run = tfs("launch", "walk", "--compose", "--no-record", "--duration", "3", timeout_s=180)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
    done = [ln for ln in run.stdout.splitlines() if "real-time factor" in ln and "done:" in ln]
    assert done and "3.000 s simulated" in done[-1] and "late commands 0" in done[-1], run.stdout[-2000:]

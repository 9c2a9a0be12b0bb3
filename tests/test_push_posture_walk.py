"""``tfs walk --push-posture`` (tfs_controller.core.push_posture, #13) through the entry point: with the
push stiffness reflex as well it walks the whole 5.1.3 schedule, which the reflex alone falls in
4.5 s after the last push, and the graph's controller, running both on its own push-force observer,
walks the same steps as in process; a 3D robot is refused in one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import last_diagnostics, tfs


def _walk(tmp: Path, name: str, *args: str) -> dict:
    done = tfs("walk", "pushes_513", "--no-agent", *args, "--bag", str(tmp / name), "--json",
               str(tmp / f"{name}.json"), timeout_s=400)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    return json.loads((tmp / f"{name}.json").read_text())


@pytest.mark.timeout(900)
def test_posture_and_stiffness_walk_the_schedule_the_reflex_alone_falls_in_and_the_graph_the_same(
        tmp_path: Path) -> None:
    reflex = _walk(tmp_path, "reflex", "--push-stiffness")
    assert reflex["fell"] and 16.3 < reflex["fall_time_s"] < 25.0  # after the last push (16-16.3 s)
    both = _walk(tmp_path, "both", "--push-stiffness", "--push-posture")
    assert not both["fell"] and both["steps"] >= 30
    assert 0.40 <= both["mean_speed_mps"] <= 0.50
    graph = _walk(tmp_path, "graph", "--push-stiffness", "--push-posture", "--mode", "graph")
    assert not graph["fell"] and graph["steps"] == both["steps"]
    assert graph["touchdown_times_s"] == pytest.approx(both["touchdown_times_s"], abs=1e-9)
    assert graph["distance_m"] == pytest.approx(both["distance_m"], abs=1e-3)  # the graph's one tick more
    diag = last_diagnostics(tmp_path / "graph", "tfs_controller: walking")
    assert int(diag["push_posture_activations"]) >= 3  # the three backward pushes, sensed


def test_a_3d_robot_is_refused_in_one_line(tmp_path: Path) -> None:
    done = tfs("walk", "--robot", "hoap1", "--pattern", "hoap1_damping", "--push-posture", "--duration", "1",
               "--bag", str(tmp_path / "b"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "--push-posture" in lines[0], done.stderr

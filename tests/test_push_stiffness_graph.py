"""The push stiffness reflex (tfs_controller.core.push_stiffness, #13) through ``tfs walk``: on the
5.1.3 schedule it carries the robot through the -40 N push the basic gait falls in, and the graph's
controller, running it on its own push-force observer, walks the same steps as in process."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import last_diagnostics, tfs

WALK = ("pushes_513", "--no-agent", "--duration", "15")


def _walk(tmp: Path, name: str, *args: str) -> dict:
    done = tfs("walk", *WALK, *args, "--bag", str(tmp / name), "--json", str(tmp / f"{name}.json"), timeout_s=400)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    return json.loads((tmp / f"{name}.json").read_text())


@pytest.mark.timeout(900)
def test_the_reflex_walks_the_push_the_basic_gait_falls_in_and_the_graph_the_same(tmp_path: Path) -> None:
    basic = _walk(tmp_path, "basic")
    assert basic["fell"] and 13.7 < basic["fall_time_s"] < 14.5  # in the -40 N push (13.7-14.1 s)
    inproc = _walk(tmp_path, "inproc", "--push-stiffness")
    graph = _walk(tmp_path, "graph", "--push-stiffness", "--mode", "graph")
    assert not inproc["fell"] and not graph["fell"]
    assert graph["steps"] == inproc["steps"]
    assert graph["touchdown_times_s"] == pytest.approx(inproc["touchdown_times_s"], abs=1e-9)
    # A walk that runs to its end is summed over one tick more in the graph (its last state).
    assert graph["distance_m"] == pytest.approx(inproc["distance_m"], abs=1e-3)
    diag = last_diagnostics(tmp_path / "graph", "tfs_controller: walking")
    assert int(diag["push_stiffness_activations"]) >= 4  # the five pushes of the first 15 s, sensed


def test_a_3d_robot_is_refused_in_one_line(tmp_path: Path) -> None:
    done = tfs("walk", "--robot", "hoap1", "--pattern", "hoap1_damping", "--push-stiffness", "--duration", "1",
               "--bag", str(tmp_path / "b"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "--push-stiffness" in lines[0] and "planar" in lines[0], done.stderr

"""The walking graph (separate ROS 2 processes, lockstep) against the in-process episode."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs


def _walk(mode: str, tmp_path: Path) -> dict:
    out = tmp_path / f"{mode}.json"
    r = tfs("walk", "--pattern", "x_sym", "--v0", "0.8", "--duration", "8", "--mode", mode,
            "--bag", str(tmp_path / f"{mode}_bag"), "--json", str(out), timeout_s=240)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return json.loads(out.read_text()) | {"stdout": r.stdout}


def _line_index(lines: list[str], text: str) -> int:
    return next(i for i, line in enumerate(lines) if text in line)


def test_graph_walk_matches_the_in_process_walk(tmp_path: Path) -> None:
    inproc = _walk("inproc", tmp_path)
    graph = _walk("graph", tmp_path)
    assert not inproc["fell"] and not graph["fell"]
    assert inproc["steps"] >= 9
    assert abs(graph["steps"] - inproc["steps"]) <= 1
    assert graph["mean_speed_mps"] == pytest.approx(inproc["mean_speed_mps"], rel=0.05)
    assert graph["step_length_m"] == pytest.approx(inproc["step_length_m"], rel=0.05)
    for topic in ("/joint_states", "/imu", "/foot_contacts", "/joint_commands", "/ground_truth/odom"):
        assert graph["message_counts"][topic] >= 0.99 * 8000, topic
    # The pattern generator starts after the bridge: tick 0 waits for the recorder to take its
    # latched /tfs_pattern (a recorder that came to it later kept only the newest pattern).
    lines = graph["stdout"].splitlines()
    assert _line_index(lines, "recording /tfs_pattern ") < _line_index(lines, "tick 0: the graph is ready")

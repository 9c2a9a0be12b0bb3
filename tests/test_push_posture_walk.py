"""``tfs walk --push-posture`` (tfs_controller.core.push_posture, #13) through the entry point: with the
push stiffness reflex as well it walks the whole 5.1.3 schedule, which the reflex alone falls in
4.5 s after the last push; the graph and 3D robots are refused in one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs


def _walk(tmp: Path, name: str, *args: str) -> dict:
    done = tfs("walk", "pushes_513", "--no-agent", *args, "--bag", str(tmp / name), "--json",
               str(tmp / f"{name}.json"), timeout_s=400)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    return json.loads((tmp / f"{name}.json").read_text())


@pytest.mark.timeout(900)
def test_posture_and_stiffness_walk_the_schedule_the_reflex_alone_falls_in(tmp_path: Path) -> None:
    reflex = _walk(tmp_path, "reflex", "--push-stiffness")
    assert reflex["fell"] and 16.3 < reflex["fall_time_s"] < 25.0  # after the last push (16-16.3 s)
    both = _walk(tmp_path, "both", "--push-stiffness", "--push-posture")
    assert not both["fell"] and both["steps"] >= 30
    assert 0.40 <= both["mean_speed_mps"] <= 0.50


@pytest.mark.parametrize("args", [("pushes_513", "--mode", "graph"),
                                  ("--robot", "hoap1", "--pattern", "hoap1_damping")])
def test_the_graph_and_a_3d_robot_are_refused_in_one_line(tmp_path: Path, args: tuple[str, ...]) -> None:
    done = tfs("walk", *args, "--push-posture", "--duration", "1", "--bag", str(tmp_path / "b"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "--push-posture" in lines[0], done.stderr

"""3D walks through the `tfs` entry point: in process against the graph, and refused mismatches."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from graph_harness import tfs

from mujoco_bridge.analysis.series import load_bag
from tfs_controller.core.walking3d import HIP_YAW


@pytest.mark.parametrize("heading_gain", ["0", "0.5"])
def test_a_3d_walk_in_the_graph_matches_the_in_process_one(tmp_path: Path, heading_gain: str) -> None:
    common = ("walk", "--robot", "hoap1", "--pattern", "hoap1_fit", "--v0", "0.3", "--duration", "4",
              "--heading-gain", heading_gain)
    inproc = tfs(*common, "--bag", str(tmp_path / "i"), "--json", str(tmp_path / "i.json"), timeout_s=120)
    assert inproc.returncode == 0, inproc.stderr
    graph = tfs(*common, "--mode", "graph", "--bag", str(tmp_path / "g"), "--json", str(tmp_path / "g.json"),
                timeout_s=300)
    assert graph.returncode == 0, graph.stderr[-2000:]
    a, b = (json.loads((tmp_path / f"{k}.json").read_text()) for k in ("i", "g"))
    assert not a["fell"] and not b["fell"]
    assert abs(a["steps"] - b["steps"]) <= 1 and a["steps"] >= 6
    # The graph's controller holds the heading too: its swing hip yaw references (recorded) leave 0.
    ref = load_bag(tmp_path / "g", ("/tfs_controller/reference",)).require("/tfs_controller/reference")
    yaw_refs = ref["position"][:, [6 + 3 * leg + HIP_YAW for leg in (0, 1)]]
    assert (float(np.max(np.abs(yaw_refs))) > 1e-3) == (heading_gain != "0")


def test_a_3d_pattern_on_a_planar_robot_and_the_reverse_are_refused_in_one_line(tmp_path: Path) -> None:
    for robot, pattern in (("nusbip", "x_hoap"), ("hoap1", "x_sym")):
        run = tfs("walk", "--robot", robot, "--pattern", pattern, "--duration", "1", "--bag", str(tmp_path / robot))
        assert run.returncode == 2
        lines = run.stderr.strip().splitlines()
        assert len(lines) == 1 and pattern in lines[0] and ("3D" in lines[0]), run.stderr

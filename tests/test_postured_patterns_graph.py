"""A pattern file with a posture chosen by walking (c_h, c_k overrides, R, omega_h) walks the graph as
it walks in process: /tfs_pattern_gen starts with the file's overrides (it once started with the
chromosome's planned posture, and x_sym_up10 fell backward at 14 s in the graph, 53 steps in process)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs

from mujoco_bridge.bag.reader import open_messages
from mujoco_bridge.state_msgs import stamp_ns


def _joint_positions(bag: Path) -> dict[int, tuple[float, ...]]:
    return {stamp_ns(m.header.stamp): tuple(m.position) for *_, m in open_messages(bag, ["/joint_states"])}


@pytest.mark.timeout(300)
def test_x_sym_up10_walks_the_graph_as_in_process(tmp_path: Path) -> None:
    walk = ["walk", "--pattern", "x_sym_up10", "--terrain", "slope:10", "--v0", "0.5", "--duration", "6"]
    runs = {}
    for mode in ("inproc", "graph"):
        bag = tmp_path / f"{mode}_bag"
        r = tfs(*walk, "--mode", mode, "--bag", str(bag), "--json", str(tmp_path / f"{mode}.json"), timeout_s=240)
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
        runs[mode] = (json.loads((tmp_path / f"{mode}.json").read_text()), _joint_positions(bag))
    (inproc, q_in), (graph, q_graph) = runs["inproc"], runs["graph"]
    assert not graph["fell"] and graph["steps"] == inproc["steps"] >= 9
    common = sorted(set(q_in) & set(q_graph))
    assert len(common) >= 5900
    assert all(q_in[t] == q_graph[t] for t in common), "the graph walk is the in-process walk"

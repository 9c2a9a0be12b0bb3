"""The supervisor's slope and phase shift reach the controller in a graph walk (tfs walk --mode graph)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import last_diagnostics, tfs

from mujoco_bridge.bag.reader import open_messages
from mujoco_bridge.state_msgs import stamp_ns
from tfs_controller.controller_node import PHASE_SHIFT_TOPIC
from tfs_pattern_gen.core.pattern_msg import HEADER_FIELDS

SLOPE = HEADER_FIELDS.index("slope_rad")


def _pattern_slopes(bag: Path) -> list[float]:
    return [float(m.data[SLOPE]) for _t, _ty, _ns, m in open_messages(bag, ["/tfs_pattern"])]


def _joint_positions(bag: Path) -> dict[int, tuple[float, ...]]:
    return {stamp_ns(m.header.stamp): tuple(m.position) for *_, m in open_messages(bag, ["/joint_states"])}


def test_graph_supervisor_slope_and_phase_shift_reach_the_controller(tmp_path: Path) -> None:
    # Level, then 5 degrees down from x = 1 m: x_sym's supervisor adapts at about 2.6 s (in-process
    # and graph alike), with c_h, c_k, the swing sole's slope and the phase shift.
    bag = tmp_path / "bag"
    r = tfs("walk", "--terrain", "profile:0@0,-5@1.0", "--v0", "0.8", "--duration", "6", "--mode", "graph",
            "--bag", str(bag), timeout_s=180)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    slopes = _pattern_slopes(bag)
    assert slopes[0] == 0.0 and any(s < -0.01 for s in slopes), slopes  # the sensed slope, downhill
    shifts = [m.data for *_, m in open_messages(bag, [PHASE_SHIFT_TOPIC])]
    assert shifts and all(0.0 <= s < 1.0 for s in shifts), shifts
    diag = last_diagnostics(bag, "tfs_controller")
    assert int(diag["phase_shifts"]) >= 1 and diag["dropped_phase_shifts"] == "0", diag  # applied, none dropped


@pytest.mark.timeout(600)
def test_undulating_terrain_3_walks_the_graph_with_each_change_at_the_tick_after_its_event(tmp_path: Path) -> None:
    # Downhill 0 -> -10 -> -15 -> -5 -> -10 -> 0 deg: with the posture changes 30-40 ms late the
    # graph fell (16.1 s, 10.6 s); the controller now holds the tick after each gait event for the
    # supervisor's decision (core.decision_gate), so each change applies where in process it does,
    # and the graph run is the in-process one.
    bag = tmp_path / "bag"
    r = tfs("walk", "undulating_3", "--mode", "graph", "--bag", str(bag), "--json", str(tmp_path / "g.json"),
            timeout_s=500)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    graph = json.loads((tmp_path / "g.json").read_text())
    events = [stamp_ns(m.header.stamp) for *_, m in open_messages(bag, ["/gait_events"])]
    patterns = [ns for _t, _ty, ns, _m in open_messages(bag, ["/tfs_pattern"])][1:]  # after the start's
    diag = last_diagnostics(bag, "tfs_controller")
    print(f"FIGURE undulating 3 graph: {graph['steps']} steps, {graph['distance_m']} m, {len(patterns)} changes "
          f"after {len(events)} events, {diag.get('supervisor_timeouts')} timeouts, "
          f"longest hold {diag.get('longest_decision_hold_ms')} ms of wall time")
    inproc = tfs("walk", "undulating_3", "--bag", str(tmp_path / "i"), "--json", str(tmp_path / "i.json"),
                 timeout_s=300)
    assert inproc.returncode == 0, inproc.stderr[-3000:]
    alone = json.loads((tmp_path / "i.json").read_text())
    assert not graph["fell"] and graph["steps"] >= 45 and len(patterns) >= 15
    # The same run: both time their gait events by the /clock stamp, and each change applies from
    # the tick after its event. (The bag's log time of a /tfs_pattern is its recorder's, not when
    # the controller applied it.)
    assert (graph["steps"], graph["touchdown_speeds_mps"]) == (alone["steps"], alone["touchdown_speeds_mps"])
    assert graph["distance_m"] == pytest.approx(alone["distance_m"], abs=1e-3)  # summaries round apart
    in_graph, in_process = _joint_positions(bag), _joint_positions(tmp_path / "i")
    assert len(in_process) >= 39_999 and len(in_graph) - len(in_process) in (0, 1)  # the graph's last state too
    assert {t: in_graph.get(t) for t in in_process} == in_process  # every tick, bit for bit
    assert diag["supervisor_timeouts"] == "0" and diag["dropped_phase_shifts"] == "0", diag

"""Variable-speed 3D walking (thesis 6.4, 7.3; issue #14): a scenario's speed_stages through `tfs walk`,
in process and in the graph, where /tfs_balance_agent switches /tfs_pattern_gen's basic pattern."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs

from mujoco_bridge.bag.reader import open_messages
from tfs_pattern_gen.core.pattern_msg import FIELDS

R_I = FIELDS.index("R_I")
OMEGA = FIELDS.index("omega_h_rad_s")


def _walk(tmp: Path, name: str, *args: str) -> dict:
    done = tfs("walk", *args, "--bag", str(tmp / name), "--json", str(tmp / f"{name}.json"), timeout_s=400)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    return json.loads((tmp / f"{name}.json").read_text()) | {"stdout": done.stdout}


@pytest.mark.timeout(900)
def test_the_step_length_scenario_switches_at_its_step_in_process_and_in_the_graph(tmp_path: Path) -> None:
    common = ("vspeed_phi_step_length", "--duration", "8")
    inproc = _walk(tmp_path, "i", *common)
    baseline = _walk(tmp_path, "b", *common, "--no-agent")
    graph = _walk(tmp_path, "g", *common, "--mode", "graph")
    scales = [float(m.data[R_I]) for *_, m in open_messages(tmp_path / "g", ["/tfs_pattern"])]  # type: ignore[attr-defined]
    print(f"FIGURE vspeed_phi_step_length, 8 s: in process {inproc['steps']} steps, {inproc['distance_m']} m; "
          f"graph {graph['steps']} steps, {graph['distance_m']} m; unadjusted {baseline['steps']} steps")
    assert inproc["speed_stages"] == [{"t_s": inproc["speed_stages"][0]["t_s"], "touchdown": 10,
                                       "pattern": "hoap1_damping_long"}]
    assert baseline["speed_stages"][0]["touchdown"] == 10
    assert "speed_stages" in inproc["stdout"]
    assert not inproc["fell"] and not graph["fell"]
    assert graph["steps"] == inproc["steps"] >= 15
    assert graph["distance_m"] == pytest.approx(inproc["distance_m"], abs=1e-3)  # the graph's summary: a tick more
    # one /tfs_pattern per decision, the stage's step length from the 10th
    assert scales[:10] == [1.0] * 10 and set(scales[10:]) == {1.2}


def test_a_stage_scenario_without_its_agent_is_refused_in_the_graph_in_one_line(tmp_path: Path) -> None:
    done = tfs("walk", "vspeed_phi_step_length", "--no-agent", "--mode", "graph", "--bag", str(tmp_path / "b"))
    assert done.returncode == 2
    assert done.stderr.strip().count("\n") == 0 and "speed_stages" in done.stderr


def test_a_stage_of_another_strategy_is_refused_in_one_line(tmp_path: Path) -> None:
    sc = tmp_path / "mixed.yaml"
    sc.write_text("name: mixed\nlaunch: walk.launch.yaml\nrobot: hoap1\npattern: hoap1_damping\nv0_mps: 0.3\n"
                  "supervisor: false\nagent: balance\nduration_s: 2\n"
                  "speed_stages: [{at_step: 3, pattern: hoap1_c1_shifted}]\n")
    done = tfs("walk", str(sc), "--bag", str(tmp_path / "b"))
    assert done.returncode == 2
    assert "pattern hoap1_c1_shifted is for strategy c1, the walk's is phi" in done.stderr


def test_frontal_searches_a_basic_pattern_of_another_speed_and_its_file_keeps_it(tmp_path: Path) -> None:
    from tfs_pattern_gen.core.pattern_file import load_pattern

    out = tmp_path / "slow.yaml"
    done = tfs("frontal", "--robot", "hoap1", "--pattern", "hoap1_fit", "--omega-h", "5.42", "--step-scale", "0.9",
               "--generations", "1", "--check-steps", "2", "--out", str(out), timeout_s=300)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    fit, slow = load_pattern("hoap1_fit").pattern, load_pattern(str(out))
    assert (slow.pattern.omega_h_rad_s, slow.pattern.R_I, slow.pattern.R_II) == (5.42, 0.9, 0.9)
    # t1, t2 as the same fractions of the step (as an online omega_h change keeps them)
    assert slow.pattern.effective_chromosome()[-2:] == pytest.approx(fit.chromosome[-2:] * fit.omega_h_rad_s / 5.42)
    assert "--omega-h 5.42 --step-scale 0.9" in slow.meta["source"]
    bad = tfs("frontal", "--pattern", "hoap1_fit", "--omega-h", "20", "--out", str(tmp_path / "x.yaml"))
    assert bad.returncode == 2 and bad.stderr.strip() == "tfs frontal: --omega-h must be within 1 .. 12 rad/s, got 20"

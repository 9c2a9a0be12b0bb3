"""The frontal balance agent as a node of the walking graph (/tfs_balance_agent, #14), and the
frontal parameters it sets on /tfs_pattern_gen; strategy 2's damping reference in the graph."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
from graph_harness import BIN, REPO, last_diagnostics, node_process, stop, tfs, wait_for_text

from mujoco_bridge.bag.reader import open_messages
from tfs_learning.balance_runner import POLICIES_DIR
from tfs_pattern_gen.core.pattern_msg import FIELDS, FIELDS_3D

C1 = FIELDS_3D.index("c1_rad")
PHI = FIELDS_3D.index("phi_m_s")
HOAP1 = ("--robot", "hoap1", "--v0", "0.3", "--no-supervisor")


def _walk(tmp: Path, name: str, *args: str) -> dict:
    done = tfs("walk", *HOAP1, *args, "--bag", str(tmp / name), "--json", str(tmp / f"{name}.json"), timeout_s=400)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    return json.loads((tmp / f"{name}.json").read_text()) | {"stdout": done.stdout}


def _pattern_values(bag: Path, index: int) -> list[float]:
    return [float(m.data[index]) for *_, m in open_messages(bag, ["/tfs_pattern"])]  # type: ignore[attr-defined]


@pytest.mark.timeout(900)
@pytest.mark.parametrize("pattern, duration_s, index", [("hoap1_c1_shifted", "32", C1), ("hoap1_damping", "8", PHI)])
def test_the_agent_node_walks_the_graph_step_for_step_as_in_process(tmp_path: Path, pattern: str, duration_s: str,
                                                                    index: int) -> None:
    # In lockstep the controller holds the tick after a touch-down for the agent's pattern, as the
    # in-process agent acts from that tick: the two runs are the same run (c1's policy falls at
    # 29.04 s, after 57 steps, in both).
    common = ("--pattern", pattern, "--agent", "balance", "--duration", duration_s)
    inproc = _walk(tmp_path, "i", *common)
    graph = _walk(tmp_path, "g", *common, "--mode", "graph")
    actions = [float(m.data) for *_, m in open_messages(tmp_path / "g", ["/tfs_balance_agent/action"])]  # type: ignore[attr-defined]
    values = _pattern_values(tmp_path / "g", index)
    diag = last_diagnostics(tmp_path / "g", "tfs_controller")
    print(f"FIGURE {pattern} agent, {duration_s} s: in process {inproc['steps']} steps (fall {inproc['fall_time_s']}), "
          f"graph {graph['steps']} steps (fall {graph['fall_time_s']}), {len(actions)} decisions, "
          f"{len(values)} /tfs_pattern, {diag.get('decision_timeouts')} decision timeouts")
    assert "balance_agent_decisions" in graph["stdout"]
    assert (graph["steps"], graph["fell"], graph["fall_time_s"]) == (inproc["steps"], inproc["fell"],
                                                                     inproc["fall_time_s"])
    assert graph["steps"] >= 15
    assert len(actions) == graph["steps"]  # one decision a touch-down
    lost = [line for line in graph["stdout"].splitlines() if "lost before the recorder" in line]
    assert len(set(values)) > 1 and len(values) == len(actions) + 1, lost  # each reached the pattern
    assert diag["decision_timeouts"] == "0" and int(diag["decisions_awaited"]) == graph["steps"]


@pytest.mark.timeout(900)
def test_the_shipped_nusbip3d_phi_policy_walks_50_steps_and_the_graph_as_in_process(tmp_path: Path) -> None:
    """Issue 14, fig. 7.8: NUSBIP-I with the phi agent on the damping pattern with eq 7.3's spring
    (k_p, beyond the thesis; it reaches the graph's controller on /tfs_pattern)."""
    common = ("--robot", "nusbip3d", "--pattern", "nusbip3d_damping_kp", "--agent", "balance", "--v0", "0.8",
              "--no-supervisor")
    runs = {}
    for name, args in (("long", ("--duration", "40")), ("i", ("--duration", "10")),
                       ("g", ("--duration", "10", "--mode", "graph"))):
        done = tfs("walk", *common, *args, "--bag", str(tmp_path / name), "--json", str(tmp_path / f"{name}.json"),
                   timeout_s=400)
        assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr[-2000:]
        runs[name] = json.loads((tmp_path / f"{name}.json").read_text())
    print(f"FIGURE nusbip3d phi agent: 40 s {runs['long']['steps']} steps; 10 s in process {runs['i']['steps']}, "
          f"graph {runs['g']['steps']} steps")
    assert not runs["long"]["fell"] and runs["long"]["steps"] >= 50
    assert (runs["g"]["steps"], runs["g"]["fell"]) == (runs["i"]["steps"], runs["i"]["fell"])
    assert runs["i"]["steps"] >= 12
    k_p = _pattern_values(tmp_path / "g", FIELDS_3D.index("k_p_nm_m"))
    assert k_p and set(k_p) == {650.0}


@pytest.mark.timeout(900)
def test_a_damping_pattern_walks_the_graph_as_in_process(tmp_path: Path) -> None:
    common = ("--pattern", "hoap1_damping", "--duration", "4")
    inproc = _walk(tmp_path, "i", *common)
    graph = _walk(tmp_path, "g", *common, "--mode", "graph")
    phi = _pattern_values(tmp_path / "g", PHI)
    print(f"FIGURE damping, 4 s: in process {inproc['steps']} steps, graph {graph['steps']} steps")
    assert phi and len(_pattern_values(tmp_path / "g", len(FIELDS))) == len(phi)
    assert not inproc["fell"] and not graph["fell"]
    assert graph["steps"] == inproc["steps"] >= 7


@pytest.mark.timeout(120)
def test_the_pattern_generator_refuses_a_frontal_parameter_its_pattern_has_no_place_for(tmp_path: Path) -> None:
    proc = node_process("tfs_pattern_gen", "pattern:=hoap1_c1_shifted", log=tmp_path / "pg.log")
    try:
        wait_for_text(tmp_path / "pg.log", "pattern hoap1_c1_shifted", 60.0)
        for name, value, why in (("frontal_phi_m_s", "0.01", "no damping reference"),
                                 ("frontal_c1_rad", "0.9", "frontal_c1_rad")):
            r = tfs("param", "set", "/tfs_pattern_gen", name, value)
            assert r.returncode == 1 and "refused" in r.stderr and why in r.stderr, r.stderr
        before = tfs("param", "get", "/tfs_pattern_gen", "frontal_c1_rad").stdout.strip()
        assert tfs("param", "set", "/tfs_pattern_gen", "frontal_c1_rad", "0.1").returncode == 0
        assert tfs("param", "get", "/tfs_pattern_gen", "frontal_c1_rad").stdout.strip() == "0.1" != before
    finally:
        assert stop(proc) == 0


@pytest.mark.timeout(120)
def test_the_agent_node_refuses_a_policy_that_does_not_fit_in_one_line(tmp_path: Path) -> None:
    c1_policy = POLICIES_DIR / "hoap1_hoap1_c1_shifted_c1.npz"
    for params in (("robot:=nusbip3d", "pattern:=nusbip3d_op2"),
                   ("pattern:=hoap1_damping", f"policy:={c1_policy}")):
        args = [str(BIN / "tfs_balance_agent"), "--ros-args", *(a for p in params for a in ("-p", p))]
        done = subprocess.run(args, capture_output=True, text=True, timeout=60, cwd=REPO)
        assert done.returncode == 2, (params, done.stderr)
        assert "Traceback" not in done.stderr and done.stderr.count("\n") == 1, done.stderr

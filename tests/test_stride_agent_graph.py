"""The stride-frequency agent as a node of the walking graph (/tfs_stride_agent, #13): the same
decisions as in process, from the stride state the controller puts on /gait_events; policies that
do not fit refused in one line, at start and while the node runs."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
from graph_harness import BIN, REPO, last_diagnostics, node_process, stop, tfs, wait_for_text

from tfs_learning.balance_runner import POLICIES_DIR as BALANCE_POLICIES

WALK = ("pushes_513", "--agent", "stride", "--duration", "8", "--no-supervisor")


@pytest.fixture(scope="module")
def policy(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("stride") / "p.npz"
    done = tfs("train", "stride", "--trials", "6", "--seed", "1", "--out", str(out), timeout_s=300)
    assert done.returncode in (0, 1) and out.exists(), done.stderr[-2000:]  # 1: not every task met
    return out


def _walk(tmp: Path, name: str, *args: str) -> dict:
    done = tfs("walk", *WALK, *args, "--bag", str(tmp / name), "--json", str(tmp / f"{name}.json"), timeout_s=400)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    return json.loads((tmp / f"{name}.json").read_text()) | {"stdout": done.stdout}


@pytest.mark.timeout(900)
def test_the_agent_node_walks_the_graph_decision_for_decision_as_in_process(tmp_path: Path, policy: Path) -> None:
    # The controller holds the tick after a touch-down for the agent's pattern, as the in-process
    # agent acts from that tick: the two runs are one run.
    inproc = _walk(tmp_path, "i", "--policy", str(policy))
    graph = _walk(tmp_path, "g", "--policy", str(policy), "--mode", "graph")
    omegas = graph["stride_agent_omega_h_rad_s"]
    controller = last_diagnostics(tmp_path / "g", "tfs_controller")
    agent = last_diagnostics(tmp_path / "g", "tfs_stride_agent")
    print(f"FIGURE stride agent, 8 s: in process {inproc['steps']} steps (fall {inproc['fall_time_s']}), graph "
          f"{graph['steps']} steps (fall {graph['fall_time_s']}), {len(omegas)} decisions")
    assert "stride_agent_decisions" in graph["stdout"]
    why = (controller, agent, omegas, inproc["stride_agent_omega_h_rad_s"])
    assert omegas == inproc["stride_agent_omega_h_rad_s"] and len(set(omegas)) > 1, why
    assert (graph["steps"], graph["fell"], graph["fall_time_s"]) == (
        inproc["steps"], inproc["fell"], inproc["fall_time_s"]), why
    # A walk that runs to its end is summed over one tick more in the graph (sim_time_s 8.001
    # against 8.0, with or without an agent): the distances may differ by that tick's travel.
    assert abs(graph["distance_m"] - inproc["distance_m"]) <= 1e-3, why
    assert len(omegas) == graph["steps"] >= 8  # one decision a touch-down
    # (diagnostics come once a wall second: the last ones may predate the final touch-downs)
    assert controller["decision_timeouts"] == "0" and 0 < int(controller["decisions_awaited"]) <= graph["steps"]
    assert agent["events_without_state"] == "0" and agent["rejected_events"] == "0"


@pytest.mark.timeout(300)
def test_a_policy_that_does_not_fit_is_refused_in_one_line(tmp_path: Path, policy: Path) -> None:
    corrupt = tmp_path / "corrupt.npz"
    corrupt.write_bytes(b"not a policy")
    other_robot = BALANCE_POLICIES / "hoap1_hoap1_c1_shifted_c1.npz"
    cases = ((tmp_path / "missing.npz", "cannot read it"), (corrupt, "cannot read it"),
             (other_robot, "made for robot 'hoap1'"))
    for path, why in cases:
        for mode in ("inproc", "graph"):
            done = tfs("walk", *WALK, "--policy", str(path), "--mode", mode, "--bag", str(tmp_path / f"b{mode}"))
            assert done.returncode == 2 and why in done.stderr, (path, mode, done.stderr)
            assert "Traceback" not in done.stderr and done.stderr.count("\n") == 1, done.stderr
            assert not (tmp_path / f"b{mode}").exists()  # refused before anything started
        node = subprocess.run([str(BIN / "tfs_stride_agent"), "--ros-args", "-p", f"policy:={path}"],
                              capture_output=True, text=True, timeout=60, cwd=REPO)
        assert node.returncode == 2 and why in node.stderr, node.stderr
        assert "Traceback" not in node.stderr and node.stderr.count("\n") == 1, node.stderr
    done = tfs("walk", *WALK, "--policy", str(policy), "--pattern", "flat_op1", "--bag", str(tmp_path / "b"))
    assert done.returncode == 2 and "learnt on pattern 'x_sym'" in done.stderr, done.stderr


@pytest.mark.timeout(120)
def test_the_node_refuses_a_policy_change_that_does_not_fit_and_keeps_its_agent(tmp_path: Path,
                                                                                policy: Path) -> None:
    proc = node_process("tfs_stride_agent", f"policy:={policy}", log=tmp_path / "agent.log")
    try:
        wait_for_text(tmp_path / "agent.log", f"policy {policy}", 60.0)
        refused = tfs("param", "set", "/tfs_stride_agent", "policy", str(tmp_path / "missing.npz"))
        assert refused.returncode == 1 and "refused" in refused.stderr and "cannot read it" in refused.stderr
        assert tfs("param", "get", "/tfs_stride_agent", "policy").stdout.strip() == str(policy)
        copy = tmp_path / "copy.npz"
        copy.write_bytes(policy.read_bytes())
        assert tfs("param", "set", "/tfs_stride_agent", "policy", str(copy)).returncode == 0
        wait_for_text(tmp_path / "agent.log", f"policy {copy}", 10.0)
    finally:
        assert stop(proc) == 0

"""Faults in the walking graph, through ``tfs walk --mode graph`` (#16): what the user sees and
what the bag keeps when a node is killed or stalled, or the bag cannot be written. Each test's
figures are the README's "Reliability" rows."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from graph_harness import BIN, REPO, node_pids, stop, wait_for_text

from mujoco_bridge.run_summary import TICK_TOPICS, summarize

ROS_DOMAIN_PER_TEST = True  # each test kills a node: its leftover ports stay in that test's domain (conftest.py)
DURATION_S = 12.0
FAULT_AFTER_S = 3.0  # wall time after tick 0


def _walk(tmp: Path, *args: str, duration_s: float = DURATION_S) -> tuple[subprocess.Popen[bytes], Path]:
    log = tmp / "walk.log"
    proc = subprocess.Popen([str(BIN / "tfs"), "walk", *args, "--mode", "graph", "--duration", str(duration_s),
                             "--timeout", "300", "--bag", str(tmp / "bag"), "--json", str(tmp / "walk.json")],
                            stdout=log.open("wb"), stderr=subprocess.STDOUT, cwd=REPO, env=dict(os.environ))
    wait_for_text(log, "tick 0: the graph is ready", 120)
    time.sleep(FAULT_AFTER_S)
    return proc, log


def _finish(proc: subprocess.Popen[bytes], log: Path) -> tuple[int, str]:
    try:
        code = proc.wait(timeout=300)
    finally:
        stop(proc)
    return code, log.read_text(errors="replace")


def _complete_to_the_end(bag: Path) -> float:
    """The bag's per-tick topics hold every tick up to its last one; returns its sim time."""
    s = summarize(bag, None)
    for name in TICK_TOPICS:
        t = s["topics"][name]
        assert t["count"] >= t["expected"] - 1, (name, t)
    return float(s["sim_time_s"])


@pytest.mark.timeout(400)
@pytest.mark.parametrize("node", ["tfs_controller", "mujoco_bridge"])
def test_a_killed_controller_or_bridge_ends_the_run_naming_it(tmp_path: Path, node: str) -> None:
    proc, log = _walk(tmp_path)
    os.kill(node_pids(proc.pid)[node], signal.SIGKILL)
    code, text = _finish(proc, log)
    assert code == 1, text[-3000:]
    assert f"[launch] {node} died with exit code -9" in text
    assert text.strip().splitlines()[-1].startswith(f"tfs walk: graph exit code 1: {node} (exit -9)")
    sim_s = _complete_to_the_end(tmp_path / "bag")
    assert 0.0 < sim_s < DURATION_S, "the bag keeps the run up to the fault"
    print(f"FIGURE kill {node}: exit {code}, bag complete to {sim_s:.3f} s sim, "
          f"{text.strip().splitlines()[-1]!r}")


@pytest.mark.timeout(400)
def test_a_killed_pattern_generator_leaves_the_robot_walking_on_its_last_pattern(tmp_path: Path) -> None:
    # Long enough that the supervisor's decision after the request (3 s + 1 s + a tfs call of wall
    # time after tick 0) comes within the run on a graph up to 2x faster than real time.
    duration_s = 30.0
    proc, log = _walk(tmp_path, duration_s=duration_s)
    os.kill(node_pids(proc.pid)["tfs_pattern_gen"], signal.SIGKILL)
    time.sleep(1.0)
    # A step-length request: the supervisor's next decision needs the pattern generator.
    asked = subprocess.run([str(BIN / "tfs"), "param", "set", "/tfs_supervisor", "step_scale", "1.1"],
                           capture_output=True, text=True, cwd=REPO, timeout=60)
    assert asked.returncode == 0, asked.stderr
    code, text = _finish(proc, log)
    assert code == 1, text[-3000:]  # a node died: the run is not clean
    assert "tfs_pattern_gen died with exit code -9" in text and "the run goes on without it" in text
    assert "refused" in text and "it is not running" in text, "the supervisor's changes are refused, with why"
    summary = json.loads((tmp_path / "walk.json").read_text())
    assert not summary["fell"] and summary["sim_time_s"] == pytest.approx(duration_s, abs=0.01)
    assert summary["steps"] >= 14
    assert summarize(tmp_path / "bag", None)["sim_time_s"] == pytest.approx(duration_s, abs=0.01)
    refusal = next(ln for ln in text.splitlines() if "it is not running" in ln)
    print(f"FIGURE kill pattern gen: exit {code}, {summary['steps']} steps, fell {summary['fell']}; {refusal!r}")


@pytest.mark.timeout(400)
def test_a_killed_balance_agent_leaves_the_robot_walking_and_the_controller_stops_waiting(tmp_path: Path) -> None:
    proc, log = _walk(tmp_path, "walk_hoap1_balance")  # hoap1_damping with its phi agent, 3D
    os.kill(node_pids(proc.pid)["tfs_balance_agent"], signal.SIGKILL)
    code, text = _finish(proc, log)
    assert code == 1, text[-3000:]  # a node died: the run is not clean
    assert "tfs_balance_agent died with exit code -9" in text and "the run goes on without it" in text
    summary = json.loads((tmp_path / "walk.json").read_text())
    assert not summary["fell"] and summary["sim_time_s"] == pytest.approx(DURATION_S, abs=0.01)
    # The first touch-down after the kill waits decision_wait_s in vain, the later ones not at all.
    assert text.count("no /tfs_pattern within decision_wait_s") == 1, text[-3000:]
    # Late commands are a wall-time figure (one wait in vain costs one here, more on a loaded
    # machine): printed, not asserted; `tfs soak` measures lateness.
    late = int(next(ln for ln in text.splitlines() if "slowest round trip" in ln).split("late commands ")[1]
               .split()[0])
    print(f"FIGURE kill balance agent: exit {code}, {summary['steps']} steps, fell {summary['fell']}, "
          f"late commands {late}")


@pytest.mark.timeout(400)
def test_a_stalled_recorder_crashes_nothing_and_its_losses_are_counted(tmp_path: Path) -> None:
    proc, log = _walk(tmp_path, "--recorder-process")  # in the bridge's process it stalls with the bridge
    recorder = node_pids(proc.pid)["recorder"]
    os.kill(recorder, signal.SIGSTOP)
    time.sleep(2.0)
    os.kill(recorder, signal.SIGCONT)
    code, text = _finish(proc, log)
    assert code == 0, text[-3000:]
    summary = json.loads((tmp_path / "walk.json").read_text())
    # The run is the bridge's 12 s, without a fall, and the recording resumes after SIGCONT.
    assert not summary["fell"] and summary["run_sim_time_s"] == pytest.approx(DURATION_S, abs=0.01)
    assert summary["sim_time_s"] == pytest.approx(DURATION_S, abs=0.01), "the recorder is delivered to again"
    counts = summarize(tmp_path / "bag", DURATION_S)["topics"]  # against the ticks the run had
    for name in TICK_TOPICS:  # (a state re-sent while tick 0 waits for the controller counts as a message)
        missing = max(0, counts[name]["expected"] - counts[name]["count"])
        assert abs(summary["recording"].get(name, 0) - missing) <= 1, (name, missing, summary["recording"])
    if summary["recording"]:
        assert "recording_losses" in text, "the losses are printed, per topic"
    done = next(ln for ln in text.splitlines() if "slowest round trip" in ln)
    held_up = done.split("slowest round trip ")[1].split(")")[0]
    print(f"FIGURE SIGSTOP recorder 2 s: exit {code}, losses {summary['recording']}, slowest round trip {held_up}")


def test_an_unwritable_bag_directory_is_refused_before_tick_0(tmp_path: Path) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    for mode in ("inproc", "graph"):
        run = subprocess.run([str(BIN / "tfs"), "walk", "--mode", mode, "--duration", "5", "--bag",
                              str(blocker / "bag")], capture_output=True, text=True, cwd=REPO, timeout=60)
        assert run.returncode == 2 and "Traceback" not in run.stderr
        want = f"tfs: error: --bag: {blocker / 'bag'}: {blocker} is not a directory"
        assert run.stderr.strip().splitlines()[-1] == want
        assert "[launch]" not in run.stdout, "nothing started"

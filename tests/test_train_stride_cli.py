"""``tfs train stride`` through the entry point: policy, JSON, learning curves, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from tests.graph_harness import tfs

from mujoco_bridge.core.robot import load_robot
from tfs_learning.core.stride_agent import StrideAgent


def test_train_writes_a_policy_its_run_and_curves(tmp_path: Path) -> None:
    policy, run = tmp_path / "policy.npz", tmp_path / "run.json"
    done = tfs("train", "stride", "--tasks", "1", "--trials", "1", "--seed", "2", "--out", str(policy),
               "--json", str(run), timeout_s=300)
    assert done.returncode in (0, 1), done.stderr  # 1: a task not met (one trial cannot meet one)
    doc = json.loads(run.read_text())
    assert doc["trials"] == 1 and doc["policy"] == str(policy) and doc["tasks"] == [1]
    assert set(doc) >= {"trials", "tasks_met", "wall_time_s", "policy"}
    assert run.with_suffix(".png").stat().st_size > 1000
    agent = StrideAgent.load(policy, load_robot("nusbip"))
    assert np.any(agent.learner.q.weights != agent.learner.q.weights[0])  # it learned something


def test_bad_tasks_and_trials_are_one_line_errors(tmp_path: Path) -> None:
    for args in (["--tasks", "9"], ["--tasks", "x"], ["--trials", "0"]):
        done = tfs("train", "stride", *args, "--out", str(tmp_path / "p.npz"))
        assert done.returncode == 2
        assert "Traceback" not in done.stderr and done.stderr.count("\n") == 1, done.stderr


def test_the_push_aids_are_in_the_trials_and_the_policy_header(tmp_path: Path) -> None:
    from tfs_learning.core.policy_file import read_policy

    policy, run = tmp_path / "aided.npz", tmp_path / "aided.json"
    done = tfs("train", "stride", "--tasks", "4", "--trials", "1", "--seed", "2", "--push-stiffness",
               "--push-posture", "--out", str(policy), "--json", str(run), timeout_s=300)
    assert done.returncode in (0, 1), done.stderr
    header, _ = read_policy(policy)
    assert header["push_posture"] is True and header["push_stiffness"] is True
    assert "--push-stiffness --push-posture" in header["command"]


def test_the_held_omega_search_counts_every_draw_at_every_omega(tmp_path: Path) -> None:
    """`--hold`: each draw's push at each held omega_h, the same pushes for every omega; no policy."""
    run = tmp_path / "hold.json"
    done = tfs("train", "stride", "--tasks", "6", "--hold", "4.36,6", "--draws", "2", "--seed", "3",
               "--hold-from", "push", "--json", str(run), timeout_s=300)
    assert done.returncode == 0, done.stderr
    doc = json.loads(run.read_text())
    assert doc["tasks"] == [6] and doc["omegas_rad_s"] == [4.36, 6.0] and doc["hold_from"] == "push"
    assert [(o["draw"], o["omega_rad_s"]) for o in doc["outcomes"]] == [(0, 4.36), (0, 6.0), (1, 4.36), (1, 6.0)]
    by_draw = {o["draw"]: o["force_n"] for o in doc["outcomes"] if o["omega_rad_s"] == 4.36}
    assert all(o["force_n"] == by_draw[o["draw"]] and o["force_n"] <= -50.0 for o in doc["outcomes"])
    for o in doc["outcomes"]:  # sensed by the observer, after the push began
        assert o["held_at_s"] is not None and o["held_at_s"] > o["push_start_s"]
    assert doc["walked"]["6"] == {w: sum(o["walked"] for o in doc["outcomes"] if o["omega_rad_s"] == float(w))
                                  for w in ("4.36", "6")}
    assert done.stdout.splitlines()[-1].split()[0] == "6"  # the table's row of task 6


def test_held_omega_and_policy_mistakes_are_one_line_errors(tmp_path: Path) -> None:
    for args in (["--hold", "9.5"], ["--hold", "fast"], ["--hold", "4.36", "--draws", "0"], []):
        done = tfs("train", "stride", "--tasks", "6", *args)
        assert done.returncode == 2, (args, done.stderr)
        assert "Traceback" not in done.stderr and done.stderr.count("\n") == 1, done.stderr


def test_durations_set_the_tasks_push_lengths(tmp_path: Path) -> None:
    run = tmp_path / "limits.json"
    done = tfs("train", "stride", "--tasks", "4", "--hold", "4.36", "--draws", "1", "--durations",
               "1,1,1,0.3,1,1", "--json", str(run), timeout_s=300)
    assert done.returncode == 0, done.stderr
    doc = json.loads(run.read_text())
    assert doc["durations_s"] == {"4": 0.3}
    for bad in ("1,2,3", "1,1,1,1,1,0", "1,1,1,1,1,x"):
        refused = tfs("train", "stride", "--hold", "4.36", "--durations", bad)
        assert refused.returncode == 2 and refused.stderr.count("\n") == 1, refused.stderr

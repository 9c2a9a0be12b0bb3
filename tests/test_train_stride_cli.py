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

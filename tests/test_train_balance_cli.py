"""``tfs train balance`` and ``tfs walk --agent balance`` through the entry point (thesis 6.3.1)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from tests.graph_harness import tfs

from tfs_learning.core.balance_agent import BalanceAgent


def test_training_writes_a_policy_its_run_and_plots_and_is_deterministic(tmp_path: Path) -> None:
    runs = []
    for k in (1, 2):
        policy, run = tmp_path / f"p{k}.npz", tmp_path / f"run{k}.json"
        done = tfs("train", "balance", "--strategy", "c1", "--trials", "3", "--target-steps", "4", "--seed", "5",
                   "--out", str(policy), "--json", str(run), timeout_s=600)
        assert done.returncode in (0, 1), done.stderr  # 1: the target was not reached
        doc = json.loads(run.read_text())
        assert set(doc) >= {"trials", "trials_to_target", "best_steps", "wall_time_s", "policy"}
        assert doc["policy"] == str(policy) and 1 <= doc["trials"] <= 3
        assert run.with_suffix(".png").stat().st_size > 1000  # the learning profile (fig. 6.7)
        if doc["trials_to_target"] is not None:
            assert doc["best_steps"] >= 4
            assert (tmp_path / f"run{k}_action_u.png").stat().st_size > 1000  # fig. 6.12
        runs.append((doc["history"], BalanceAgent.load(policy, "hoap1", "c1").learner.q.weights))
    assert [(t["steps"], t["time_walked_s"]) for t in runs[0][0]] == [(t["steps"], t["time_walked_s"])
                                                                       for t in runs[1][0]]
    assert np.array_equal(runs[0][1], runs[1][1])  # the same seed learns the same weights


def test_a_trained_policy_walks_and_a_wrong_one_is_refused_in_one_line(tmp_path: Path) -> None:
    policy = tmp_path / "p.npz"
    tfs("train", "balance", "--trials", "1", "--target-steps", "3", "--out", str(policy), timeout_s=300)
    done = tfs("walk", "--robot", "hoap1", "--pattern", "hoap1_basic", "--agent", "balance", "--policy", str(policy),
               "--duration", "1.5", "--no-supervisor", "--bag", str(tmp_path / "bag"), timeout_s=300)
    assert "balance_agent_decisions" in done.stdout, done.stderr
    for args in (["--robot", "nusbip3d", "--pattern", "nusbip3d_op2"], ["--robot", "hoap1", "--pattern", "hoap1_fit"]):
        bad = tfs("walk", *args, "--agent", "balance", "--policy", str(policy), "--duration", "1",
                  "--bag", str(tmp_path / "bad"))
        assert bad.returncode == 2 and "Traceback" not in bad.stderr and bad.stderr.count("\n") == 1, bad.stderr
    graph = tfs("walk", "--robot", "nusbip3d", "--pattern", "nusbip3d_op2", "--agent", "balance", "--policy",
                str(policy), "--mode", "graph", "--duration", "1", "--bag", str(tmp_path / "g"))
    assert graph.returncode == 2 and graph.stderr.count("\n") == 1, graph.stderr  # before any node starts
    assert not (tmp_path / "g").exists()


def test_bad_balance_arguments_are_one_line_errors(tmp_path: Path) -> None:
    for args in (["--trials", "0"], ["--robot", "nusbip"], ["--pattern", "hoap1_fit"], ["--target-steps", "1"]):
        done = tfs("train", "balance", *args, "--out", str(tmp_path / "p.npz"))
        assert done.returncode == 2, (args, done.stderr)
        assert "Traceback" not in done.stderr and done.stderr.count("\n") == 1, (args, done.stderr)


def test_a_scenario_names_its_agent_and_no_agent_gives_the_baseline(tmp_path: Path) -> None:
    with_agent = tfs("walk", "walk_hoap1_balance", "--duration", "2", "--bag", str(tmp_path / "a"), timeout_s=300)
    baseline = tfs("walk", "walk_hoap1_balance", "--duration", "2", "--no-agent", "--bag", str(tmp_path / "b"),
                   timeout_s=300)
    assert with_agent.returncode == 0 and "balance_agent_decisions" in with_agent.stdout, with_agent.stderr
    assert baseline.returncode == 0 and "balance_agent_decisions" not in baseline.stdout, baseline.stderr


def test_a_policy_keeps_the_heading_gain_it_was_trained_with(tmp_path: Path) -> None:
    policy, run = tmp_path / "p.npz", tmp_path / "run.json"
    done = tfs("train", "balance", "--pattern", "hoap1_c1_shifted", "--trials", "1", "--target-steps", "3",
               "--heading-gain", "0.5", "--out", str(policy), "--json", str(run), timeout_s=300)
    assert done.returncode in (0, 1), done.stderr
    doc = json.loads(run.read_text())
    assert doc["heading_gain"] == 0.5 and "--heading-gain 0.5" in doc["command"]
    assert BalanceAgent.load(policy, "hoap1", "c1").heading_gain == 0.5
    walk = tfs("walk", "--robot", "hoap1", "--pattern", "hoap1_c1_shifted", "--agent", "balance", "--policy",
               str(policy), "--duration", "1", "--no-supervisor", "--bag", str(tmp_path / "bag"), timeout_s=300)
    assert "trained with heading gain 0.5; this walk uses 0" in walk.stderr, walk.stderr


def test_the_pre_learning_search_walks_on_from_its_states(tmp_path: Path) -> None:
    """`tfs train balance --prelearn` branches the episode once per action at each touch-down: the
    branches walk (until session 19 every copy of an Episode fell within a second, 0 of 50 states)."""
    run = tmp_path / "prelearn.json"
    done = tfs("train", "balance", "--robot", "hoap1", "--pattern", "hoap1_basic", "--strategy", "c1", "--prelearn",
               "--states", "4", "--json", str(run), timeout_s=600)
    assert done.returncode == 0, done.stderr
    doc = json.loads(run.read_text())
    assert len(doc["states"]) == 4 and doc["restarts"] == 0
    assert all(s["walked_on"] and s["surviving_actions"] == 41 for s in doc["states"])  # every c1 of +-0.02
    assert np.isfinite(doc["bound_theta_rad"]) and doc["bound_theta_rad"] < 0.05


def test_a_pre_learning_search_too_short_for_bounds_says_so(tmp_path: Path) -> None:
    """Two states: neither is walked 3 steps beyond, so there are no bounds yet; said in words and
    null in the JSON (it printed nan before)."""
    run = tmp_path / "prelearn.json"
    done = tfs("train", "balance", "--prelearn", "--states", "2", "--json", str(run), timeout_s=600)
    assert done.returncode == 0, done.stderr
    assert "bounds: none yet" in done.stdout and "nan" not in done.stdout, done.stdout
    doc = json.loads(run.read_text())
    assert doc["bound_theta_rad"] is None and doc["bound_theta_dot_rad_s"] is None


def test_check_s_trains_on_until_the_policy_learning_off_walks_the_check(tmp_path: Path) -> None:
    """`--check-s S`: a trial that walks S s is followed by a learning-off walk of S s; one that
    falls leaves training going; the policy written is one whose check walked through, and `tfs walk`
    with it walks what the check walked."""
    policy, run = tmp_path / "p.npz", tmp_path / "run.json"
    done = tfs("train", "balance", "--pattern", "hoap1_damping", "--strategy", "phi", "--target-steps", "4",
               "--check-s", "4", "--trials", "30", "--seed", "1", "--out", str(policy), "--json", str(run),
               timeout_s=600)
    doc = json.loads(run.read_text())
    history, checks = doc["history"], doc["checks"]
    assert doc["check_s"] == 4.0 and checks, done.stderr
    for c in checks:  # a check only after a trial that walked the S s
        assert not history[c["trial"] - 1]["fell"] and history[c["trial"] - 1]["time_walked_s"] == 4.0
    assert all(c["fell"] for c in checks[:-1]), "training stops at the first check that walks through"
    assert all(c["passed"] == (not c["fell"]) for c in checks), "without --check-spread a check passes on no fall"
    assert all(c["lateral_spread"] is None for c in checks)  # 8 steps: below the 50 a spread needs
    assert doc["trials_to_target"] == next(t["trial"] for t in history if t["steps"] >= 4)
    if doc["trials_to_check"] is None:
        assert done.returncode == 1 and checks[-1]["fell"]
        return
    assert done.returncode == 0 and doc["trials_to_check"] == checks[-1]["trial"] == doc["trials"]
    assert "learning off it walked 4 s" in done.stdout
    summary = tmp_path / "walk.json"
    tfs("walk", "--robot", "hoap1", "--pattern", "hoap1_damping", "--agent", "balance", "--policy", str(policy),
        "--v0", "0.3", "--no-supervisor", "--duration", "4", "--json", str(summary), "--bag", str(tmp_path / "bag"),
        timeout_s=300)
    walked = json.loads(summary.read_text())
    assert not walked["fell"] and walked["steps"] == checks[-1]["steps"]
    print(f"FIGURE check-s: {len(checks)} checks, {sum(c['fell'] for c in checks)} fell, policy after trial "
          f"{doc['trials_to_check']}, walked {walked['steps']} steps")


def test_a_check_shorter_than_the_target_or_a_spread_without_a_check_is_refused_in_one_line() -> None:
    done = tfs("train", "balance", "--pattern", "hoap1_damping", "--strategy", "phi", "--check-s", "8",
               "--out", "/nonexistent/p.npz", timeout_s=120)
    assert done.returncode == 2 and "--check-s" in done.stderr and "shorter than the 50 steps" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1, done.stderr
    alone = tfs("train", "balance", "--pattern", "hoap1_damping", "--strategy", "phi", "--check-spread", "0.1",
                "--out", "/nonexistent/p.npz", timeout_s=120)
    assert alone.returncode == 2 and "--check-spread" in alone.stderr and "needs --check-s" in alone.stderr
    assert len(alone.stderr.strip().splitlines()) == 1, alone.stderr
    for flag in (["--check-s", "300"], ["--check-spread", "0.1"], ["--prelearn"]):
        scenario = tfs("train", "balance", "--scenario", "vspeed_phi_frequency", *flag, "--out", "/nonexistent/d",
                       timeout_s=120)
        assert scenario.returncode == 2 and flag[0] in scenario.stderr and "not with --scenario" in scenario.stderr
        assert len(scenario.stderr.strip().splitlines()) == 1, scenario.stderr

"""``tfs sweep push`` through the entry point: the largest push walked through (baseline)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs

from tfs_controller.cli.sweep_cmd import largest_survived


def test_largest_survived_stops_at_the_first_fall() -> None:
    rows = [{"value": v, "fell": f} for v, f in ((-10, False), (-30, True), (-20, False), (-40, False))]
    assert largest_survived(rows) == -20
    assert largest_survived([{"value": 10, "fell": True}]) is None


def test_sweep_push_finds_a_light_push_walked_and_a_hard_one_not(tmp_path: Path) -> None:
    out = tmp_path / "push.json"
    run = tfs("sweep", "push", "--from", "10", "--to", "400", "--step", "390", "--push-duration-s", "0.25",
              "--change-at", "1.0", "--duration", "3", "--json", str(out), timeout_s=300)
    assert run.returncode == 0, run.stderr[-2000:]
    doc = json.loads(out.read_text())
    assert [r["fell"] for r in doc["results"]] == [False, True]
    assert doc["largest_force_n"] == 10 and doc["largest_impulse_n_s"] == 2.5


def test_sweep_push_refuses_a_non_positive_duration(tmp_path: Path) -> None:
    run = tfs("sweep", "push", "--from", "10", "--to", "20", "--step", "10", "--push-duration-s", "0",
              "--json", str(tmp_path / "p.json"))
    assert run.returncode == 2 and "Traceback" not in run.stderr and "--push-duration-s" in run.stderr


@pytest.mark.parametrize(("flag", "key", "force", "duration", "start"), [
    # -40 N for 0.4 s early in a stance (5.06 s): x_sym falls 1.4 s later; walked as its equivalent
    # up-slope (the force sensed by the observer) it walks 5 s on.
    ("--push-posture", "push_posture", "-40", "0.4", "5.06"),
    # -60 N for 0.3 s from 5.30 s: x_sym falls 2 s later; with the stance knee stiffened while the
    # push is sensed (the observer's estimate) it walks 5 s on.
    ("--push-stiffness", "push_stiffness", "-60", "0.3", "5.3"),
])
def test_a_push_response_walks_a_backward_push_the_basic_pattern_falls_under(
        tmp_path: Path, flag: str, key: str, force: str, duration: str, start: str) -> None:
    falls = {}
    for flags in ((), (flag,)):
        out = tmp_path / f"push{len(flags)}.json"
        run = tfs("sweep", "push", "--from", force, "--to", force, "--step", "10", "--push-duration-s", duration,
                  "--change-at", start, "--duration", "5", *flags, "--json", str(out), timeout_s=300)
        assert run.returncode == 0, run.stderr[-2000:]
        doc = json.loads(out.read_text())
        assert doc[key] is bool(flags)
        falls[bool(flags)] = doc["results"][0]["fell"]
    assert falls == {False: True, True: False}


def test_the_push_posture_refuses_a_pattern_without_slope_regressions(tmp_path: Path) -> None:
    run = tfs("sweep", "push", "--from", "-10", "--to", "-10", "--step", "10", "--pattern", "flat_op1",
              "--push-posture", "--json", str(tmp_path / "p.json"))
    assert run.returncode == 2 and "Traceback" not in run.stderr and "slope regression" in run.stderr, run.stderr


def test_at_phase_starts_the_push_that_far_into_the_first_step_from_change_at(tmp_path: Path) -> None:
    starts = {}
    for phase in ("0", "0.5"):
        out = tmp_path / f"phase{phase}.json"
        run = tfs("sweep", "push", "--from", "10", "--to", "10", "--step", "10", "--change-at", "2.0",
                  "--at-phase", phase, "--duration", "1", "--json", str(out), timeout_s=300)
        assert run.returncode == 0, run.stderr[-2000:]
        doc = json.loads(out.read_text())
        assert doc["at_phase"] == float(phase)
        starts[phase] = doc["push_start_s"]
        assert f"push start {starts[phase]:.4f} s" in run.stdout
    # x_sym from 0.8 m/s: touch-downs every 0.71 s, the first after 2.0 s at about 2.11 s
    assert 2.0 <= starts["0"] < 2.0 + 0.75
    assert starts["0.5"] - starts["0"] == pytest.approx(0.5 * 0.712, abs=0.01)


def test_at_phase_out_of_a_step_is_refused(tmp_path: Path) -> None:
    run = tfs("sweep", "push", "--from", "10", "--to", "10", "--step", "10", "--at-phase", "1",
              "--json", str(tmp_path / "p.json"))
    assert run.returncode == 2 and "Traceback" not in run.stderr and "--at-phase" in run.stderr, run.stderr


def test_the_stride_agent_takes_part_with_its_policy(tmp_path: Path) -> None:
    """--agent stride: the policy's agent sets omega_h at each touch-down (this one always by
    momentum estimation, eqs 5.2-5.5: a higher omega_h under a forward push), so the walk differs."""
    from mujoco_bridge.core.robot import load_robot
    from tfs_learning.core.stride_agent import StrideAgent, StrideAgentConfig

    policy = tmp_path / "momentum.npz"
    config = StrideAgentConfig(layers=4, table_size=1 << 10, q_threshold=1e9)
    StrideAgent(config, load_robot("nusbip"), 4.36, 0.3).save(policy, {"pattern": "x_sym"})
    speeds = {}
    for agent in (("--agent", "none"), ("--agent", "stride", "--policy", str(policy))):
        out = tmp_path / f"{agent[1]}.json"
        run = tfs("sweep", "push", "--from", "20", "--to", "20", "--step", "10", "--push-duration-s", "2",
                  "--change-at", "2.0", "--duration", "1", *agent, "--json", str(out), timeout_s=300)
        assert run.returncode == 0, run.stderr[-2000:]
        doc = json.loads(out.read_text())
        assert doc["agent"] == agent[1] and (doc["policy"] is None) == (agent[1] == "none")
        speeds[agent[1]] = (doc["results"][0]["mean_speed_mps"], doc["results"][0]["steps"])
    assert speeds["stride"] != speeds["none"], speeds


@pytest.mark.parametrize("args, why", [(("--agent", "stride", "--policy", "/nonexistent.npz"), "cannot read it"),
                                       (("--policy", "/nonexistent.npz"), "needs --agent stride")])
def test_a_stride_policy_that_cannot_be_used_is_refused(tmp_path: Path, args: tuple[str, ...], why: str) -> None:
    run = tfs("sweep", "push", "--from", "10", "--to", "10", "--step", "10", *args, "--json", str(tmp_path / "p.json"))
    assert run.returncode == 2 and "Traceback" not in run.stderr and why in run.stderr, run.stderr


def test_a_range_runs_either_way() -> None:
    """--from -10 --to -30 --step 10 sweeps -10, -20, -30 (it used to run nothing and say so as a result)."""
    import argparse

    from tfs_controller.cli.sweep_cmd import _values

    assert _values(argparse.Namespace(from_=-10.0, to=-30.0, step=10.0)) == [-10.0, -20.0, -30.0]
    assert _values(argparse.Namespace(from_=10.0, to=30.0, step=10.0)) == [10.0, 20.0, 30.0]
    assert _values(argparse.Namespace(from_=5.0, to=5.0, step=1.0)) == [5.0]

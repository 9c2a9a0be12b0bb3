"""``tfs analyze`` / ``tfs render`` on bags recorded in the tests themselves (no DDS)."""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from mujoco_bridge.analysis.kinematics import skeleton
from mujoco_bridge.analysis.series import load_bag
from mujoco_bridge.analysis.synthetic import ScriptedWalk, record_scripted_walk, record_standing
from mujoco_bridge.bag.reader import open_messages
from mujoco_bridge.cli import analyze_cmd
from mujoco_bridge.core.mjcf import build_model
from mujoco_bridge.core.robot import FEET, JOINT_NAMES, load_robot
from mujoco_bridge.core.terrain import parse_terrain

ROBOT = load_robot("nusbip")


def _analyze(*argv: str) -> int:
    parser = argparse.ArgumentParser(prog="tfs")
    analyze_cmd.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["analyze", *argv])
    return int(args.func(args))


@pytest.fixture(scope="module")
def walk_bag(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, ScriptedWalk]:
    bag = tmp_path_factory.mktemp("walk") / "bag"
    return bag, record_scripted_walk(bag, ROBOT, ScriptedWalk(duration_s=3.6))


@pytest.fixture(scope="module")
def stand_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    bag = tmp_path_factory.mktemp("stand") / "bag"
    record_standing(bag, duration_s=0.3)
    return bag


def test_kinematics_match_mujoco() -> None:
    model = build_model(ROBOT, parse_terrain("flat"))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = np.r_[rng.uniform(-1, 1), rng.uniform(0.5, 1.0), rng.uniform(-0.5, 0.5), rng.uniform(-0.8, 0.8, 6)]
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        sk = skeleton(ROBOT, q[None, :2], q[None, 2], {n: q[None, 3 + i] for i, n in enumerate(JOINT_NAMES)})
        for f in FEET:
            for body, pts in ((f"{f}_shank", sk.legs[f].knee), (f"{f}_foot", sk.legs[f].ankle)):
                xpos = data.body(body).xpos
                assert np.allclose(pts[0], xpos[[0, 2]], atol=1e-9), body


def test_raw_decoding_matches_rosbags(stand_bag: Path) -> None:
    bs = load_bag(stand_bag)
    js = bs.require("/joint_states")
    msgs = [m for _, _, _, m in open_messages(stand_bag, ["/joint_states"])]
    assert js.names == list(JOINT_NAMES)
    for fld in ("position", "velocity", "effort"):
        assert np.array_equal(js[fld], np.array([getattr(m, fld) for m in msgs]))
    odom = bs.require("/ground_truth/odom")
    ref = np.array([[m.pose.pose.position.z, m.pose.pose.orientation.y, m.twist.twist.linear.x]
                    for _, _, _, m in open_messages(stand_bag, ["/ground_truth/odom"])])
    assert np.array_equal(np.c_[odom["position"][:, 2], odom["orientation"][:, 1], odom["linear"][:, 0]], ref)
    # /foot_contacts has an empty velocity array: its payload carries serializer slack after the last field
    fc = bs.require("/foot_contacts")
    assert fc["position"].shape == (len(msgs), 8) and fc["velocity"].shape == (len(msgs), 0)
    assert set(np.unique(fc["position"])) <= {0.0, 1.0} and fc["effort"].sum() > 0


def test_analyze_scripted_walk(walk_bag: tuple[Path, ScriptedWalk], tmp_path: Path) -> None:
    bag, walk = walk_bag
    assert _analyze(str(bag), "--out", str(tmp_path / "out"), "--json", str(tmp_path / "s.json")) == 0
    s = json.loads((tmp_path / "s.json").read_text())
    assert s["touchdowns"] == len(walk.touchdowns_s)
    # The walking summary (tfs_controller.gait_summary, as tfs walk) counts a step per touch-down the
    # controller's tracker confirms, starting in right stance: the scripted walk's first landing, on
    # the foot already in stance, is not a new step. The tracker confirms 3 ticks after contact.
    counted = len(s["touchdown_times_s"])
    assert s["steps"] == counted and counted >= len(walk.touchdowns_s) - 1
    assert np.allclose(s["touchdown_times_s"], walk.touchdowns_s[-counted:], atol=0.0025)
    assert np.allclose(s["touchdown_speeds_mps"], walk.touchdown_speeds[-counted:], atol=2e-3)
    assert s["fixed_point_speed_mps"] == pytest.approx(walk.fixed_point, abs=2e-3)
    # 4 steps: too few return-map pairs for a multiplier (test_floquet_multiplier_... has enough)
    assert s["floquet_multiplier"] is None and "needed" in s["floquet_withheld"]
    assert np.allclose(s["x0_times_s"], np.array(walk.touchdowns_s[:-1]) + walk.step_period_s / 2, atol=2e-3)
    assert s["step_length_m"] == pytest.approx(walk.step_length_m, abs=5e-3)  # tfs walk's definition
    assert not s["fell"] and s["reference_topic"] == "/pattern/reference"
    assert s["zmp_outside_support_share"] < 0.01  # only the ticks the tracker takes to confirm a touch-down
    for name in ("velocity", "stick", "joints", "return_map", "zmp", "grf"):
        assert (tmp_path / "out" / f"{name}.png").stat().st_size > 10_000
    assert "![stick](stick.png)" in (tmp_path / "out" / "report.md").read_text()


def test_floquet_multiplier_comes_with_its_fit_quality_or_is_withheld(tmp_path: Path) -> None:
    walk = ScriptedWalk(duration_s=6.4)  # 8 steps: 7 pairs, the 5 nearest the fixed point fitted
    record_scripted_walk(tmp_path / "bag", ROBOT, walk)
    assert _analyze(str(tmp_path / "bag"), "--json", str(tmp_path / "s.json")) == 0
    s = json.loads((tmp_path / "s.json").read_text())
    assert s["floquet_multiplier"] == pytest.approx(walk.multiplier, abs=0.02)  # a transient the fit explains
    assert s["floquet_fit_r2"] >= 0.99 and s["return_map_fit_points"] == 5 and s["floquet_withheld"] is None

    # Speeds that differ by noise alone (a converged cycle): the slope of their scatter is not reported.
    from mujoco_bridge.analysis.events import Step, return_map

    rng = np.random.default_rng(0)
    steps = [Step("left", 0, 1, 0.0, 0.7, 0.748 + 0.001 * rng.standard_normal(), 0.3, None) for _ in range(40)]
    rm = return_map(steps)
    assert rm.multiplier is None and rm.slope is not None and rm.r_squared is not None and rm.r_squared < 0.8
    assert rm.fit_points == 39 // 2 and "R^2" in (rm.withheld or "")  # the half of 39 pairs nearest


def test_analyze_standing_skips_step_plots(stand_bag: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _analyze(str(stand_bag), "--out", str(tmp_path), "--json", str(tmp_path / "s.json")) == 0
    s = json.loads((tmp_path / "s.json").read_text())
    counts = load_bag(stand_bag).counts
    assert s["touchdowns"] == 0 and s["steps"] == 0 and not s["fell"]
    assert s["sim_time_s"] == pytest.approx(counts["/joint_states"] * 1e-3)  # N recorded ticks of 1 ms
    out = capsys.readouterr().out
    assert "ZMP plot skipped" in out and "return map skipped" in out
    assert sorted(p.name for p in tmp_path.glob("*.png")) == ["joints.png", "stick.png", "velocity.png"]


def test_analyze_matches_walking_episode(tmp_path: Path) -> None:
    episode = pytest.importorskip("tfs_controller.episode")
    from tfs_pattern_gen.core.pattern_file import load_pattern

    bag = tmp_path / "ep"
    res = episode.run_episode(ROBOT, parse_terrain("flat"), load_pattern("x_sym").pattern, 0.8, 2.5, bag_dir=bag)
    assert _analyze(str(bag), "--out", str(tmp_path / "out"), "--json", str(tmp_path / "s.json")) == 0
    s = json.loads((tmp_path / "s.json").read_text())
    assert s["touchdowns"] == res.touchdowns
    assert np.allclose(s["touchdown_times_s"], res.touchdown_times_s, atol=1e-6)
    assert np.allclose(s["touchdown_speeds_mps"], res.touchdown_speeds_mps, atol=1e-4)
    assert s["fell"] == res.fell
    if res.fell:  # the episode checks every FALL_CHECK_TICKS ticks
        assert abs(s["fall_time_s"] - res.fall_time_s) <= 0.006
    assert s["distance_m"] == pytest.approx(res.distance_m, abs=0.01)


def _one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip()
    assert err.startswith("tfs analyze: error: ") and "\n" not in err and "Traceback" not in err
    return err


def test_bad_bags_get_one_line(walk_bag: tuple[Path, ScriptedWalk], tmp_path: Path,
                               capsys: pytest.CaptureFixture[str]) -> None:
    assert _analyze(str(tmp_path / "missing")) == 2
    assert "no such bag" in _one_line_error(capsys)
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "empty_0.mcap").write_bytes(b"")
    assert _analyze(str(empty)) == 2
    assert "empty" in _one_line_error(capsys)
    torn = tmp_path / "torn"
    shutil.copytree(walk_bag[0], torn)
    mcap = next(torn.glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    assert _analyze(str(torn)) == 2
    assert "truncated" in _one_line_error(capsys)
    other = tmp_path / "other"  # a bag, but no robot run in it
    from rosgraph_msgs.msg import Clock

    from mujoco_bridge.inproc_recorder import InprocRecorder
    from mujoco_bridge.state_msgs import CLOCK

    with InprocRecorder(other) as rec:
        rec.record(CLOCK, Clock(), 1)
    assert _analyze(str(other)) == 2
    assert "/joint_states" in _one_line_error(capsys)


def test_render_few_frames(walk_bag: tuple[Path, ScriptedWalk], tmp_path: Path) -> None:
    from mujoco_bridge.analysis.render import gl_backend

    if gl_backend() is None:
        pytest.skip("no headless GL backend (egl/osmesa)")
    out = tmp_path / "run.mp4"
    # Through the entry point, with no GL variable: tfs chooses the backend (tests/test_robot_in_bag.py
    # renders a `tfs run` bag the same way).
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")}
    proc = subprocess.run([str(Path(sys.executable).parent / "tfs"), "render", str(walk_bag[0]), "--out", str(out),
                           "--fps", "6", "--duration", "1.0"], capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stderr
    assert "7 frames" in proc.stdout
    assert out.stat().st_size > 1000 and (tmp_path / "run_strip.png").stat().st_size > 1000


def test_render_falls_back_when_egl_cannot_make_a_context(walk_bag: tuple[Path, ScriptedWalk], tmp_path: Path) -> None:
    """EGL loads but has no vendor library (a broken install): tfs render re-runs itself with OSMesa when
    libOSMesa is there, else says in one line what to install."""
    from mujoco_bridge.glenv import headless_candidates

    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")}
    env["__EGL_VENDOR_LIBRARY_FILENAMES"] = str(tmp_path / "no_vendor.json")  # glvnd: no EGL driver
    out = tmp_path / "run.mp4"
    proc = subprocess.run([str(Path(sys.executable).parent / "tfs"), "render", str(walk_bag[0]), "--out", str(out),
                           "--fps", "6", "--duration", "0.5"], capture_output=True, text=True, timeout=120, env=env)
    if "osmesa" in headless_candidates():
        assert proc.returncode == 0, proc.stderr
        assert "4 frames" in proc.stdout and "osmesa" in proc.stdout and out.stat().st_size > 1000
    else:
        assert proc.returncode == 2 and "no headless GL backend" in proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1

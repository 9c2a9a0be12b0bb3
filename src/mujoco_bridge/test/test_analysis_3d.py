"""``tfs analyze`` / ``tfs render`` on 3D bags recorded in the tests themselves (a scripted walk, no DDS)."""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from mujoco_bridge.analysis.events import build_run
from mujoco_bridge.analysis.kinematics3d import euler_zyx, sagittal, skeleton_3d
from mujoco_bridge.analysis.series import load_bag
from mujoco_bridge.analysis.synthetic import ScriptedWalk, record_scripted_walk
from mujoco_bridge.analysis.synthetic3d import HIP_ROLL_REFERENCE_GAIN, ScriptedWalk3D, record_scripted_walk_3d
from mujoco_bridge.cli import analyze_cmd
from mujoco_bridge.core.mjcf import build_model, joint_qpos_order
from mujoco_bridge.core.robot import CONTACT_POINTS, FEET, load_robot
from mujoco_bridge.core.sim import euler_from_quat_wxyz
from mujoco_bridge.core.terrain import parse_terrain

ROBOT = load_robot("hoap1")
TFS = str(Path(sys.executable).parent / "tfs")
NO_GL_ENV = ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")
FRONTAL_PLOTS = ("lateral", "hip_roll", "frontal_stick")
SAGITTAL_PLOTS = ("velocity", "stick", "joints", "return_map", "zmp", "grf")


def _analyze(*argv: str) -> int:
    parser = argparse.ArgumentParser(prog="tfs")
    analyze_cmd.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["analyze", *argv])
    return int(args.func(args))


@pytest.fixture(scope="module")
def walk_bag(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, ScriptedWalk3D]:
    bag = tmp_path_factory.mktemp("walk3d") / "bag"
    return bag, record_scripted_walk_3d(bag, ROBOT, ScriptedWalk3D(duration_s=3.6))


def _random_qpos(rng: np.random.Generator) -> np.ndarray:
    quat = rng.normal(size=4)
    return np.r_[rng.uniform(-1, 1, 3), quat / np.linalg.norm(quat), rng.uniform(-0.8, 0.8, 12)]


def test_kinematics_3d_match_mujoco() -> None:
    model = build_model(ROBOT, parse_terrain("flat"))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    radius = ROBOT.foot.contact_radius_m
    for _ in range(5):
        q = _random_qpos(rng)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        joints = {n: q[None, 7 + i] for i, n in enumerate(joint_qpos_order(ROBOT))}
        sk = skeleton_3d(ROBOT, q[None, :3], q[None, 3:7], joints)
        roll, pitch, yaw = euler_zyx(q[None, 3:7])
        assert np.allclose([roll[0], pitch[0], yaw[0]], euler_from_quat_wxyz(q[3:7]), atol=1e-12)
        for f in FEET:
            leg = sk.legs[f]
            for body, pts in ((f"{f}_thigh", leg.hip), (f"{f}_shank", leg.knee), (f"{f}_foot", leg.ankle)):
                assert np.allclose(pts[0], data.body(body).xpos, atol=1e-12), body
            assert np.allclose(leg.foot_rot[0], data.body(f"{f}_foot").xmat.reshape(3, 3), atol=1e-12)
            # The sole points are the contact spheres' bottoms (their centres one radius up the foot's z).
            down = radius * leg.foot_rot[0][:, 2]
            site = {p: data.site(p).xpos - down for p in CONTACT_POINTS if p.startswith(f + "_")}
            assert np.allclose(leg.heel[0], 0.5 * (site[f"{f}_heel_inner"] + site[f"{f}_heel_outer"]), atol=1e-12)
            assert np.allclose(leg.toe[0], 0.5 * (site[f"{f}_toe_inner"] + site[f"{f}_toe_outer"]), atol=1e-12)
            inner = 0.5 * (site[f"{f}_heel_inner"] + site[f"{f}_toe_inner"])
            outer = 0.5 * (site[f"{f}_heel_outer"] + site[f"{f}_toe_outer"])
            shift = (ROBOT.foot.toe_length_m - ROBOT.foot.heel_length_m) / 2 * leg.foot_rot[0][:, 0]
            assert np.allclose(leg.sole_inner[0] + shift, inner, atol=1e-12)
            assert np.allclose(leg.sole_outer[0] + shift, outer, atol=1e-12)
        flat = sagittal(sk)
        assert np.allclose(flat.legs["left"].ankle[0], data.body("left_foot").xpos[[0, 2]], atol=1e-12)


def test_the_scripted_walk_keeps_its_feet_on_their_lines_and_flat(walk_bag: tuple[Path, ScriptedWalk3D]) -> None:
    """The generator's inverse kinematics and the analysis's forward kinematics agree."""
    bag, walk = walk_bag
    run = build_run(load_bag(bag), ROBOT)
    assert run.frontal is not None
    sk = run.frontal.skel
    stance = np.array([FEET[int(t // walk.step_period_s) % 2] for t in run.t])
    for side, y in (("left", 0.5 * ROBOT.hip_spacing_m), ("right", -0.5 * ROBOT.hip_spacing_m)):
        leg = sk.legs[side]
        assert np.allclose(leg.ankle[:, 1], y, atol=1e-9)  # its line, in stance and swing
        assert np.allclose(leg.foot_rot, np.eye(3), atol=1e-9)  # the sole flat, pointing ahead
        on = stance == side
        assert np.allclose(leg.heel[on, 2], 0.0, atol=1e-9)  # the stance sole on the ground
    assert np.allclose(run.frontal.com_y, sk.hip_centre[:, 1])
    assert np.ptp(run.frontal.com_y) == pytest.approx(2 * walk.sway_m, rel=1e-3)


def test_analyze_a_3d_bag_writes_the_frontal_plots_and_fields(
        walk_bag: tuple[Path, ScriptedWalk3D], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bag, walk = walk_bag
    out = tmp_path / "out"
    assert _analyze(str(bag), "--out", str(out), "--json", str(tmp_path / "s.json")) == 0  # no --robot
    assert "note:" not in capsys.readouterr().out  # the robot came from /robot_description
    s = json.loads((tmp_path / "s.json").read_text())
    assert s["robot"] == "hoap1" and s["model"] == "3d" and not s["fell"]
    assert s["reference_topic"] == "/tfs_controller/reference"
    # The sagittal analysis as for a planar bag (the 3D points projected on x-z).
    assert s["touchdowns"] == len(walk.touchdowns_s)
    assert s["step_length_m"] == pytest.approx(walk.step_length_m, abs=2e-3)
    assert np.allclose(s["x0_times_s"], np.array(walk.touchdowns_s[:len(s["x0_times_s"])]) + walk.step_period_s / 2,
                       atol=2e-3)
    # The frontal answers the script was written with (A = sway_m, Ts = step_period_s).
    assert s["lateral_sway_amplitude_m"] == pytest.approx(walk.sway_m, abs=1e-4)
    assert s["max_lateral_speed_mps"] == pytest.approx(walk.lateral_touchdown_speed, rel=1e-3)
    v_td = np.array(s["lateral_touchdown_speeds_mps"])
    assert len(v_td) == s["touchdowns"] == len(s["touchdown_feet"])
    # At a touch-down the CoM moves fastest, toward the new stance foot (left: +y); the tracker confirms 3 ms later.
    signs = np.array([1.0 if f == "left" else -1.0 for f in s["touchdown_feet"]])
    assert np.allclose(v_td, signs * walk.lateral_touchdown_speed, rtol=2e-3)
    assert s["lateral_zero_speed_phase"] == pytest.approx(0.5, abs=0.01)  # v_y = 0 mid-step (thesis fig. 6.10)
    assert s["lateral_drift_m"] == pytest.approx(0.0, abs=1e-6) and s["heading_change_rad"] == 0.0
    assert s["trunk_roll_max_abs_rad"] == 0.0
    # Hip roll reference = gain x hip roll: the RMS error is (gain - 1) x the hip rolls' RMS.
    run = build_run(load_bag(bag), ROBOT)
    rolls = np.concatenate([run.joints[f"{f}_hip_roll"] for f in FEET])
    expected = (HIP_ROLL_REFERENCE_GAIN - 1.0) * math.sqrt(float(np.mean(rolls ** 2)))
    assert s["hip_roll_rms_error_rad"] == pytest.approx(expected, abs=2e-4)
    for name in SAGITTAL_PLOTS + FRONTAL_PLOTS:
        assert (out / f"{name}.png").stat().st_size > 10_000, name
    report = (out / "report.md").read_text()
    assert "![frontal_stick](frontal_stick.png)" in report and "lateral sway amplitude" in report
    assert "left_hip_roll" in report


def test_a_3d_bag_without_its_description_is_analysed_as_hoap1_with_a_note(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "bag"
    record_scripted_walk_3d(bag, ROBOT, ScriptedWalk3D(duration_s=1.2), describe=False)
    assert "/robot_description" not in load_bag(bag).types
    assert _analyze(str(bag), "--json", str(tmp_path / "s.json")) == 0
    assert "note: a 3D run without /robot_description: analysed as hoap1" in capsys.readouterr().out
    assert json.loads((tmp_path / "s.json").read_text())["robot"] == "hoap1"


def test_a_planar_robot_for_a_3d_bag_is_one_line(walk_bag: tuple[Path, ScriptedWalk3D],
                                                capsys: pytest.CaptureFixture[str]) -> None:
    assert _analyze(str(walk_bag[0]), "--robot", "nusbip") == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("tfs analyze: error: ") and "\n" not in err
    assert "a 3D run (12 joints in /joint_states)" in err and "--robot" in err


def test_a_planar_bag_has_no_frontal_fields_or_plots(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    record_scripted_walk(bag, load_robot("nusbip"), ScriptedWalk(duration_s=2.2))
    assert _analyze(str(bag), "--out", str(tmp_path / "out"), "--json", str(tmp_path / "s.json")) == 0
    s = json.loads((tmp_path / "s.json").read_text())
    assert s["robot"] == "nusbip" and "model" not in s and not any(k.startswith("lateral") for k in s)
    assert sorted(p.stem for p in (tmp_path / "out").glob("*.png")) == sorted(SAGITTAL_PLOTS)


def _render(bag: Path, out: Path, *argv: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in NO_GL_ENV}  # tfs chooses the backend
    return subprocess.run([TFS, "render", str(bag), "--out", str(out), *argv], capture_output=True, text=True,
                          timeout=180, env=env)


def test_the_3d_track_camera_follows_the_trunk_at_the_robot_scale() -> None:
    from mujoco_bridge.analysis.render import TRACK_3D_DISTANCE_HEIGHTS, camera_for, track_camera
    from mujoco_bridge.core.mjcf import standing_hip_height

    assert camera_for(ROBOT, None) == "track" and camera_for(load_robot("nusbip"), None) == "side"
    model = build_model(ROBOT, parse_terrain("flat"))
    cam = track_camera(model, ROBOT)
    assert cam.type == mujoco.mjtCamera.mjCAMERA_TRACKING and model.body(cam.trackbodyid).name == "trunk"
    height = standing_hip_height(ROBOT) + ROBOT.trunk.length_m  # 0.48 m: HOAP-1's height
    assert cam.distance == pytest.approx(TRACK_3D_DISTANCE_HEIGHTS * height) and height == pytest.approx(0.48)
    assert 90.0 < cam.azimuth < 180.0  # from ahead and to the right: the frontal sway shows


def test_render_a_3d_bag(walk_bag: tuple[Path, ScriptedWalk3D], tmp_path: Path) -> None:
    from mujoco_bridge.analysis.render import gl_backend

    if gl_backend() is None:
        pytest.skip("no headless GL backend (egl/osmesa)")
    import imageio_ffmpeg

    for camera in (None, "front", "side"):  # None: the default for 3D, track
        out = tmp_path / f"run_{camera}.mp4"
        proc = _render(walk_bag[0], out, "--fps", "6", "--duration", "3.0", *(("--camera", camera) if camera else ()))
        assert proc.returncode == 0, proc.stderr
        assert "19 frames" in proc.stdout and "note:" not in proc.stdout
        frames = [np.frombuffer(f, np.uint8) for f in list(imageio_ffmpeg.read_frames(str(out)))[1:]]
        assert len(frames) == 19 and min(float(f.std()) for f in frames) > 5.0  # pictures, not blank frames
        assert out.with_name(out.stem + "_strip.png").stat().st_size > 1000


def test_render_a_planar_bag_with_the_front_camera_is_one_line(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    record_scripted_walk(bag, load_robot("nusbip"), ScriptedWalk(duration_s=0.5))
    proc = _render(bag, tmp_path / "run.mp4", "--camera", "front")
    assert proc.returncode == 2
    assert proc.stderr.strip() == "tfs render: error: the planar model of nusbip has no front camera (side or track)"
    assert not (tmp_path / "run.mp4").exists()


def test_analyze_a_3d_physics_walk(tmp_path: Path) -> None:
    """A walk of the 3D simulation and controller (``tfs walk --robot hoap1``): the frontal analysis runs on it."""
    bag = tmp_path / "walk"
    walk = subprocess.run([TFS, "walk", "--robot", "hoap1", "--pattern", "hoap1_fit", "--v0", "0.3",
                           "--duration", "2.0", "--bag", str(bag), "--json", str(tmp_path / "walk.json")],
                          capture_output=True, text=True, timeout=180)
    assert walk.returncode == 0, walk.stdout[-2000:] + walk.stderr[-2000:]
    assert _analyze(str(bag), "--out", str(tmp_path / "out"), "--json", str(tmp_path / "s.json")) == 0
    s = json.loads((tmp_path / "s.json").read_text())
    w = json.loads((tmp_path / "walk.json").read_text())
    assert s["robot"] == "hoap1" and s["model"] == "3d" and s["steps"] == w["steps"] >= 2
    assert len(s["lateral_touchdown_speeds_mps"]) == s["touchdowns"]
    if not s["fell"]:
        assert 0.005 < s["lateral_sway_amplitude_m"] < 0.5 * ROBOT.hip_spacing_m + 0.03  # between the feet
    assert s["hip_roll_rms_error_rad"] is not None and s["trunk_roll_max_abs_rad"] < 0.8
    for name in FRONTAL_PLOTS:
        assert (tmp_path / "out" / f"{name}.png").stat().st_size > 10_000, name

"""Video of a recorded run: the MuJoCo model posed from /joint_states and /ground_truth/odom.

No physics is stepped: each frame sets qpos = [x, z, pitch, joints] from the
bag (3D: [x, y, z, quaternion, joints in the model's order]) and runs
mj_forward (kinematics, and the CoM the tracking cameras need), then renders
offscreen. MUJOCO_GL must name a headless backend (egl or osmesa) before
mujoco is imported: ``tfs`` sets it first thing (``mujoco_bridge.glenv``);
``gl_backend`` checks that one works.

Cameras: ``side`` and (3D models) ``front`` are the model's, which follow the
CoM; ``track`` is a free camera following the trunk: from the side for a
planar run, from the front-right three-quarter, at a distance scaled to the
robot's height, for a 3D one (the default camera of a 3D run).
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.analysis.bag_robot import resolve_robot
from mujoco_bridge.analysis.events import is_3d_joint_names
from mujoco_bridge.analysis.kinematics import trunk_pitch
from mujoco_bridge.analysis.series import BagSeries, load_bag
from mujoco_bridge.bag.reader import BagError
from mujoco_bridge.core.robot import JOINT_NAMES, RobotSpec

WIDTH, HEIGHT, FPS = 640, 360, 30
STRIP_FRAMES = 6
CAMERAS = ("side", "front", "track")
# The 3D track camera: azimuth 135 deg looks from +x, -y (ahead of the robot, on its right) towards it,
# a little above, from this many robot heights away.
TRACK_3D_AZIMUTH_DEG, TRACK_3D_ELEVATION_DEG, TRACK_3D_DISTANCE_HEIGHTS = 135.0, -15.0, 2.0


class RenderError(RuntimeError):
    """No headless GL backend, or rendering failed; ``str`` is one line."""


def _probe(backend: str) -> bool:
    """Whether ``backend`` can create a context (tried in a child: a failed GL init can abort)."""
    code = ("import mujoco; m = mujoco.MjModel.from_xml_string('<mujoco/>');"
            "r = mujoco.Renderer(m, 8, 8); r.render()")
    env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
    try:
        return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, timeout=60).returncode == 0
    except subprocess.TimeoutExpired:
        return False


def gl_backend(candidates: list[str] | None = None) -> str | None:
    """The first backend of ``candidates`` that can render (default: MUJOCO_GL if set, else egl, osmesa)."""
    if candidates is None:
        chosen = os.environ.get("MUJOCO_GL")
        candidates = [chosen] if chosen else ["egl", "osmesa"]
    for b in candidates:
        if _probe(b):
            return b
    return None


@dataclass
class Poses:
    """qpos per video frame."""

    t: NDArray[np.float64]
    qpos: NDArray[np.float64]  # (frames, 9); 3D: (frames, 7 + 12)


def _continuous_quaternions(quat: NDArray[np.float64]) -> NDArray[np.float64]:
    """q and -q are one orientation: flip signs so neighbours agree, and interpolation stays short."""
    dots = np.einsum("ij,ij->i", quat[1:], quat[:-1])
    signs = np.concatenate([[1.0], np.cumprod(np.where(dots < 0.0, -1.0, 1.0))])
    return quat * signs[:, None]


def frame_poses(bs: BagSeries, fps: float = FPS, start_s: float | None = None,
                duration_s: float | None = None, robot: RobotSpec | None = None) -> Poses:
    """Sample the run at ``fps`` on the /joint_states time base (``robot``: a 3D one poses its free joint)."""
    js = bs.require("/joint_states")
    odom = bs.require("/ground_truth/odom")
    t0 = float(js.t[0]) if start_s is None else start_s
    t1 = float(js.t[-1]) if duration_s is None else min(float(js.t[-1]), t0 + duration_s)
    t = np.arange(t0, t1 + 1e-9, 1.0 / fps, dtype=np.float64)
    if robot is not None and robot.is_3d:
        return Poses(t, _poses_3d(bs.path, t, js, odom, robot))
    if is_3d_joint_names(js.names):
        raise BagError(bs.path, f"a 3D run ({len(js.names)} joints in /joint_states) but the robot is planar: "
                       "pass --robot with the 3D robot the run used")
    q = np.empty((t.size, 3 + len(JOINT_NAMES)))
    q[:, 0] = np.interp(t, odom.t, odom["position"][:, 0])
    q[:, 1] = np.interp(t, odom.t, odom["position"][:, 2])
    q[:, 2] = np.interp(t, odom.t, trunk_pitch(odom["orientation"]))
    for k, name in enumerate(JOINT_NAMES):
        q[:, 3 + k] = np.interp(t, js.t, js.column("position", name))
    return Poses(t, q)


def _poses_3d(bag: Path, t: NDArray[np.float64], js: Any, odom: Any, robot: RobotSpec) -> NDArray[np.float64]:
    """qpos of the floating-base model: position, quaternion w x y z, the joints in its qpos order."""
    from mujoco_bridge.core.mjcf import joint_qpos_order, root_size

    order = joint_qpos_order(robot)
    missing = [n for n in order if n not in js.names]
    if missing:
        raise BagError(bag, f"/joint_states lacks joints {missing}")
    n_root, _ = root_size(robot)
    q = np.empty((t.size, n_root + len(order)))
    for k in range(3):
        q[:, k] = np.interp(t, odom.t, odom["position"][:, k])
    quat = _continuous_quaternions(odom["orientation"][:, [3, 0, 1, 2]])  # odom: x y z w
    for k in range(4):
        q[:, 3 + k] = np.interp(t, odom.t, quat[:, k])
    q[:, 3:7] /= np.linalg.norm(q[:, 3:7], axis=1, keepdims=True)
    for k, name in enumerate(order):
        q[:, n_root + k] = np.interp(t, js.t, js.column("position", name))
    return q


def camera_for(robot: RobotSpec, camera: str | None) -> str:
    """The camera to use (default: side for a planar robot, track for a 3D one); RenderError if it has none."""
    camera = camera or ("track" if robot.is_3d else "side")
    if camera not in CAMERAS:
        raise RenderError(f"unknown camera {camera!r} ({', '.join(CAMERAS)})")
    if camera == "front" and not robot.is_3d:  # core.mjcf gives only 3D models a front camera
        raise RenderError(f"the {robot.model} model of {robot.name} has no front camera (side or track)")
    return camera


def track_camera(model: Any, robot: RobotSpec) -> Any:
    """A free camera that follows the trunk body (MuJoCo moves it with the body, not its turns)."""
    import mujoco

    from mujoco_bridge.core.mjcf import standing_hip_height

    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    cam.trackbodyid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "trunk")
    if robot.is_3d:  # the robot in 3D: the lateral sway and roll show, and the frame scales with the robot
        height_m = standing_hip_height(robot) + robot.trunk.length_m
        cam.distance = TRACK_3D_DISTANCE_HEIGHTS * height_m
        cam.azimuth, cam.elevation = TRACK_3D_AZIMUTH_DEG, TRACK_3D_ELEVATION_DEG
    else:  # following the trunk from the side, a little above: wider than "side"
        cam.distance, cam.azimuth, cam.elevation = 3.5, 90.0, -12.0
    return cam


def render_frames(poses: Poses, robot: str | RobotSpec = "nusbip", camera: str | None = None, width: int = WIDTH,
                  height: int = HEIGHT) -> Iterator[NDArray[np.uint8]]:
    """RGB frames (height, width, 3) of the posed model; ``camera``: one of CAMERAS (default: side for a
    planar robot, track for a 3D one)."""
    import mujoco

    from mujoco_bridge.core.mjcf import build_model
    from mujoco_bridge.core.robot import load_robot
    from mujoco_bridge.core.terrain import parse_terrain

    spec = load_robot(robot) if isinstance(robot, str) else robot
    camera = camera_for(spec, camera)
    model = build_model(spec, parse_terrain("flat"))
    if camera != "track" and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
        raise RenderError(f"the {spec.model} model of {spec.name} has no {camera} camera")
    data = mujoco.MjData(model)
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as err:  # GL context errors come in several types
        raise RenderError(f"cannot create a {os.environ.get('MUJOCO_GL', 'default')} GL context: {err}") from None
    cam: str | mujoco.MjvCamera = track_camera(model, spec) if camera == "track" else camera
    try:
        for q in poses.qpos:
            data.qpos[:] = q
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera=cam)
            yield renderer.render().copy()
    finally:
        renderer.close()


def write_video(frames: Iterator[NDArray[np.uint8]], path: Path, fps: float = FPS, width: int = WIDTH,
                height: int = HEIGHT, keep_every: int = 0) -> list[NDArray[np.uint8]]:
    """Encode H.264 (yuv420p, plays everywhere) with imageio-ffmpeg's ffmpeg; returns every
    ``keep_every``-th frame (for the strip)."""
    import imageio_ffmpeg

    path.parent.mkdir(parents=True, exist_ok=True)
    writer = imageio_ffmpeg.write_frames(str(path), (width, height), fps=fps, codec="libx264",
                                         pix_fmt_out="yuv420p", macro_block_size=8, quality=7,
                                         ffmpeg_log_level="error")
    writer.send(None)  # start the encoder
    kept = []
    try:
        for i, frame in enumerate(frames):
            writer.send(np.ascontiguousarray(frame))
            if keep_every and i % keep_every == 0:
                kept.append(frame)
    finally:
        writer.close()
    return kept


def write_strip(frames: list[NDArray[np.uint8]], path: Path) -> Path:
    """Frames side by side in one PNG."""
    from PIL import Image

    Image.fromarray(np.concatenate(frames, axis=1)).save(path)
    return path


def render_bag(bag: Path | str, out: Path, robot: str | None = None, camera: str | None = None, fps: float = FPS,
               start_s: float | None = None, duration_s: float | None = None,
               notes: list[str] | None = None) -> tuple[Path, Path, int]:
    """Video and frame strip of a run; returns (video, strip, frame count).

    ``robot`` None: the bag's (``analysis.bag_robot``: nusbip for a planar bag; a guess is noted in
    ``notes``); ``camera`` None: side for a planar run, track for a 3D one."""
    bs = load_bag(bag, ["/joint_states", "/ground_truth/odom"])
    spec, note = resolve_robot(bs, robot)
    if note and notes is not None:
        notes.append(note)
    camera = camera_for(spec, camera)  # before the video file is opened
    poses = frame_poses(bs, fps, start_s, duration_s, spec)
    every = max(1, poses.t.size // STRIP_FRAMES)
    kept = write_video(render_frames(poses, spec, camera), out, fps, keep_every=every)
    strip = write_strip(kept[:STRIP_FRAMES], out.with_name(out.stem + "_strip.png"))
    return out, strip, int(poses.t.size)

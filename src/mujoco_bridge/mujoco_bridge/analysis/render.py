"""Video of a recorded run: the MuJoCo model posed from /joint_states and /ground_truth/odom.

No physics is stepped: each frame sets qpos = [x, z, pitch, joints] from the
bag and runs mj_forward (kinematics, and the CoM the tracking cameras need),
then renders offscreen. MUJOCO_GL must name a headless backend (egl or
osmesa) before mujoco is imported: ``tfs`` sets it first thing
(``mujoco_bridge.glenv``); ``gl_backend`` checks that one works.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.analysis.kinematics import trunk_pitch
from mujoco_bridge.analysis.series import BagSeries, load_bag
from mujoco_bridge.core.robot import JOINT_NAMES

WIDTH, HEIGHT, FPS = 640, 360, 30
STRIP_FRAMES = 6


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
    qpos: NDArray[np.float64]  # (frames, 9)


def frame_poses(bs: BagSeries, fps: float = FPS, start_s: float | None = None,
                duration_s: float | None = None) -> Poses:
    """Sample the run at ``fps`` on the /joint_states time base."""
    js = bs.require("/joint_states")
    odom = bs.require("/ground_truth/odom")
    t0 = float(js.t[0]) if start_s is None else start_s
    t1 = float(js.t[-1]) if duration_s is None else min(float(js.t[-1]), t0 + duration_s)
    t = np.arange(t0, t1 + 1e-9, 1.0 / fps, dtype=np.float64)
    q = np.empty((t.size, 3 + len(JOINT_NAMES)))
    q[:, 0] = np.interp(t, odom.t, odom["position"][:, 0])
    q[:, 1] = np.interp(t, odom.t, odom["position"][:, 2])
    q[:, 2] = np.interp(t, odom.t, trunk_pitch(odom["orientation"]))
    for k, name in enumerate(JOINT_NAMES):
        q[:, 3 + k] = np.interp(t, js.t, js.column("position", name))
    return Poses(t, q)


def render_frames(poses: Poses, robot: str = "nusbip", camera: str = "side", width: int = WIDTH,
                  height: int = HEIGHT) -> Iterator[NDArray[np.uint8]]:
    """RGB frames (height, width, 3) of the posed model; ``camera``: side (the model's) or track."""
    import mujoco

    from mujoco_bridge.core.mjcf import build_model
    from mujoco_bridge.core.robot import load_robot
    from mujoco_bridge.core.terrain import parse_terrain

    model = build_model(load_robot(robot), parse_terrain("flat"))
    data = mujoco.MjData(model)
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as err:  # GL context errors come in several types
        raise RenderError(f"cannot create a {os.environ.get('MUJOCO_GL', 'default')} GL context: {err}") from None
    cam: str | mujoco.MjvCamera = camera
    if camera == "track":
        # A free camera following the trunk from the side, a little above: wider than "side".
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        cam.trackbodyid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        cam.distance, cam.azimuth, cam.elevation = 3.5, 90.0, -12.0
    elif camera != "side":
        raise RenderError(f"unknown camera {camera!r} (side or track)")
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


def render_bag(bag: Path | str, out: Path, robot: str = "nusbip", camera: str = "side", fps: float = FPS,
               start_s: float | None = None, duration_s: float | None = None) -> tuple[Path, Path, int]:
    """Video and frame strip of a run; returns (video, strip, frame count)."""
    bs = load_bag(bag, ["/joint_states", "/ground_truth/odom"])
    poses = frame_poses(bs, fps, start_s, duration_s)
    every = max(1, poses.t.size // STRIP_FRAMES)
    kept = write_video(render_frames(poses, robot, camera), out, fps, keep_every=every)
    strip = write_strip(kept[:STRIP_FRAMES], out.with_name(out.stem + "_strip.png"))
    return out, strip, int(poses.t.size)

"""``tfs render BAG --out RUN.mp4``: headless video of a recorded run, plus a frame strip PNG."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

from mujoco_bridge.bag.reader import BagError
from mujoco_bridge.cli.argtypes import nonnegative_float, positive_float
from mujoco_bridge.core.errors import ConfigError


def _gl_ready() -> int | None:
    """None when MUJOCO_GL (chosen by ``tfs`` before mujoco was imported) renders; otherwise
    re-run this command with a headless backend that does, or the exit status of the error.

    The backend is bound when mujoco is imported, so a different one needs a fresh process."""
    from mujoco_bridge.analysis import render
    from mujoco_bridge.glenv import CHOSEN_ENV, headless_candidates

    current = os.environ.get("MUJOCO_GL") or "glfw"  # unset: MuJoCo's default, glfw (needs a display)
    if render.gl_backend([current]):
        return None
    if "MUJOCO_GL" in os.environ and not os.environ.get(CHOSEN_ENV):  # the user's own choice: theirs to change
        print(f"tfs render: error: MUJOCO_GL={current} cannot create a GL context here (unset it to let tfs "
              "choose, or try egl / osmesa)", file=sys.stderr)
        return 2
    others = [b for b in headless_candidates() if b != current]
    backend = render.gl_backend(others)
    if backend is None:
        print("tfs render: error: no headless GL backend (tried egl, osmesa; install libegl1 and libegl-mesa0, "
              "or libosmesa6)", file=sys.stderr)
        return 2
    env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
    env.pop(CHOSEN_ENV, None)
    return subprocess.run([sys.executable, "-m", "mujoco_bridge.cli.main", *sys.argv[1:]], env=env).returncode


def _run(args: argparse.Namespace) -> int:
    from mujoco_bridge.analysis import render

    status = _gl_ready()
    if status is not None:
        return status
    notes: list[str] = []
    try:
        video, strip, n = render.render_bag(args.bag, Path(args.out), args.robot, args.camera, args.fps,
                                            args.start, args.duration, notes)
    except (BagError, ConfigError, render.RenderError) as err:
        print(f"tfs render: error: {err}", file=sys.stderr)
        return 2
    for note in notes:
        print(f"note: {note}")
    print(f"{video}: {n} frames at {args.fps:g} fps ({render.WIDTH}x{render.HEIGHT}, {os.environ['MUJOCO_GL']}); "
          f"strip {strip}")
    return 0


def register(subparsers: Any) -> None:
    """Add ``render`` to the ``tfs`` parser."""
    p = subparsers.add_parser("render", help="video of a recorded run (model posed from the bag)")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--out", required=True, help="video file (.mp4)")
    p.add_argument("--camera", choices=("side", "front", "track"),
                   help="side, front (3D models): the model's cameras, following the CoM; track: a free camera "
                        "following the trunk, from the side (planar) or the front-right (3D) (default: side for "
                        "a planar run, track for a 3D one)")
    p.add_argument("--robot", help="robot name or YAML the run used (default: nusbip for a planar bag; for a 3D "
                   "bag the robot its /robot_description names, else hoap1)")
    p.add_argument("--fps", type=positive_float, default=30.0)
    p.add_argument("--start", type=nonnegative_float, help="first frame at this sim time [s]")
    p.add_argument("--duration", type=positive_float, help="render this many seconds")
    p.set_defaults(func=_run)

"""``tfs render BAG --out RUN.mp4``: headless video of a recorded run, plus a frame strip PNG."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from mujoco_bridge.bag.reader import BagError
from mujoco_bridge.cli.argtypes import nonnegative_float, positive_float
from mujoco_bridge.core.errors import ConfigError


def _run(args: argparse.Namespace) -> int:
    from mujoco_bridge.analysis import render  # imports nothing GL-related yet

    if "MUJOCO_GL" not in os.environ:
        backend = render.gl_backend()  # must be chosen before mujoco is first imported
        if backend is None:
            print("tfs render: error: no headless GL backend (tried egl, osmesa; install libegl1 or "
                  "libosmesa6 and PyOpenGL)", file=sys.stderr)
            return 2
        os.environ["MUJOCO_GL"] = backend
        os.environ.setdefault("PYOPENGL_PLATFORM", backend)
    try:
        video, strip, n = render.render_bag(args.bag, Path(args.out), args.robot, args.camera, args.fps,
                                            args.start, args.duration)
    except (BagError, ConfigError, render.RenderError) as err:
        print(f"tfs render: error: {err}", file=sys.stderr)
        return 2
    print(f"{video}: {n} frames at {args.fps:g} fps ({render.WIDTH}x{render.HEIGHT}, {os.environ['MUJOCO_GL']}); "
          f"strip {strip}")
    return 0


def register(subparsers: Any) -> None:
    """Add ``render`` to the ``tfs`` parser."""
    p = subparsers.add_parser("render", help="video of a recorded run (model posed from the bag)")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--out", required=True, help="video file (.mp4)")
    p.add_argument("--camera", choices=("side", "track"), default="side")
    p.add_argument("--robot", default="nusbip", help="robot name or YAML (the bag does not store it)")
    p.add_argument("--fps", type=positive_float, default=30.0)
    p.add_argument("--start", type=nonnegative_float, help="first frame at this sim time [s]")
    p.add_argument("--duration", type=positive_float, help="render this many seconds")
    p.set_defaults(func=_run)

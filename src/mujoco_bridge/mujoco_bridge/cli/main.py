"""``tfs``: one entry point, one sub-module per command group.

Each command module exposes ``register(subparsers)`` which adds its parser and
sets ``func`` (taking the parsed namespace, returning an exit status).
"""

from __future__ import annotations

import argparse
import importlib
import io
import os
import sys

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.glenv import ensure_gl_backend, unusable_choice
from mujoco_bridge.rosenv import ensure_local_dds

COMMAND_MODULES = (
    "mujoco_bridge.cli.run_cmd",
    "mujoco_bridge.cli.launch_cmd",
    "mujoco_bridge.cli.param_cmd",
    "mujoco_bridge.cli.bag_cmd",
    "mujoco_bridge.cli.analyze_cmd",
    "mujoco_bridge.cli.replay_cmd",
    "mujoco_bridge.cli.render_cmd",
    "mujoco_bridge.cli.soak_cmd",
    "tfs_pattern_gen.cli.optimize_cmd",
    "tfs_controller.cli.walk_cmd",
    "tfs_controller.cli.sweep_cmd",
    "tfs_controller.cli.posture_cmd",
    "tfs_controller.cli.bench_cmd",
    "tfs_controller.cli.fit_cmd",
    "tfs_controller.cli.zmp_cmd",
    "tfs_controller.cli.frontal_cmd",
    "tfs_learning.cli.train_cmd",
)


def command_module(name: str) -> str | None:
    """The module of command ``name`` (each ``<pkg>.cli.<name>_cmd`` registers one), or None."""
    return next((m for m in COMMAND_MODULES if m.rsplit(".", 1)[-1] == f"{name}_cmd"), None)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Every command's parser, or only command ``only``'s: ``tfs param`` then imports neither
    MuJoCo nor the controller (a second less per call)."""
    parser = argparse.ArgumentParser(prog="tfs", description="TFS biped walking stack")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    sub = parser.add_subparsers(dest="command", required=True)
    wanted = command_module(only) if only else None
    for name in (wanted,) if wanted else COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as err:
            if err.name is None or not name.startswith(err.name):
                raise
            continue  # a command group not built yet
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Exit 2 on bad input (one line naming the option, or the file and field); anything else
    unexpected is one line too, exit 1, with the traceback under ``--debug``."""
    if isinstance(sys.stdout, io.TextIOWrapper):
        # A line printed reaches a pipe or log file at once, in its order with the errors on
        # stderr (a run's summary line before its failure line, without PYTHONUNBUFFERED).
        sys.stdout.reconfigure(line_buffering=True)
    ensure_local_dds()
    # Before build_parser: importing the command modules imports mujoco, which binds its GL backend then.
    ensure_gl_backend()
    problem = unusable_choice()
    if problem:
        print(f"tfs: error: {problem}", file=sys.stderr)
        return 2
    words = [a for a in (sys.argv[1:] if argv is None else argv) if not a.startswith("-")]
    args = build_parser(words[0] if words else None).parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ConfigError as err:
        print(f"tfs: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("tfs: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `tfs ... | head`: the reader left; nothing to report
        sys.stdout = open(os.devnull, "w")
        return 141
    except Exception as err:
        if args.debug:
            raise
        where = f" ({type(err).__name__})" if str(err) else type(err).__name__
        print(f"tfs {args.command}: error: {err}{where}; rerun with --debug for the traceback", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())

"""``tfs bag info|recover``: inspect and repair recorded bags (no rclpy)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from mujoco_bridge.bag import BagError, bag_info, format_info, recover_bag


def _info(args: argparse.Namespace) -> int:
    try:
        info = bag_info(args.bag)
    except BagError as err:
        print(f"tfs bag info: error: {err}", file=sys.stderr)
        return 2
    print(json.dumps(info, indent=2) if args.json else format_info(info))
    return 0


def _recover(args: argparse.Namespace) -> int:
    try:
        res = recover_bag(args.bag)
    except BagError as err:
        print(f"tfs bag recover: error: {err}", file=sys.stderr)
        return 2
    if res.status == "ok":
        print(f"{res.bag_dir}: bag is fine (metadata.yaml and MCAP summary readable); nothing to do")
        return 0
    kept = ", ".join(p.name for p in res.damaged_files)
    print(
        f"{res.bag_dir}: recovered {res.message_count} messages on {len(res.topics)} topic(s)"
        f" ({(res.end_ns - res.start_ns) / 1e9:.3f} s); dropped {res.dropped_bytes} bytes of torn tail;"
        f" original kept as {kept}"
    )
    return 0


def register(subparsers: Any) -> None:
    """Add the ``bag`` command group to the ``tfs`` parser."""
    parser = subparsers.add_parser("bag", help="inspect and repair recorded rosbag2 bags")
    sub = parser.add_subparsers(dest="bag_command", required=True)

    info = sub.add_parser("info", help="summary like `ros2 bag info`")
    info.add_argument("bag", help="bag directory")
    info.add_argument("--json", action="store_true", help="print the summary as JSON")
    info.set_defaults(func=_info)

    rec = sub.add_parser("recover", help="make a killed recording readable (keeps *.mcap.damaged)")
    rec.add_argument("bag", help="bag directory")
    rec.set_defaults(func=_recover)

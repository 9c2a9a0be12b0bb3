"""``tfs train stride --hold OMEGAS``: the held-omega search over the learning tasks (``tfs_learning.stride_hold``).

Prints, per task, how many of the draws walk through at each held omega_h, and writes every
trial to ``--json``. A progress bar on stderr; deterministic for ``--seed``.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from mujoco_bridge.cli.argtypes import float_list
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.robot import RobotSpec
from tfs_controller.core.push_posture import PushPosture
from tfs_controller.core.push_stiffness import PushStiffnessConfig
from tfs_learning.core.stride_agent import StrideAgentConfig
from tfs_learning.stride_hold import HoldOutcome, hold_search
from tfs_learning.train_stride import Task
from tfs_pattern_gen.core.tfs import TfsPattern


def parse_omegas(text: str, config: StrideAgentConfig) -> tuple[float, ...]:
    """``3.5,4.36,6`` within the agent's action range (table 5.2)."""
    values = float_list(text, "--hold", "omega_h values (rad/s), e.g. 3.5,4.36,6")
    lo, hi = config.omega_min_rad_s, config.omega_max_rad_s
    bad = [v for v in values if not lo <= v <= hi]
    if bad:
        raise ConfigError("--hold", "value", f"{bad[0]:g} rad/s is outside the action set's {lo:g}-{hi:g} rad/s")
    return tuple(sorted(set(values)))


def run_hold(args: argparse.Namespace, robot: RobotSpec, pattern: TfsPattern, posture: PushPosture | None,
             tasks: tuple[Task, ...], config: StrideAgentConfig) -> int:
    if args.draws < 1:
        raise ConfigError("--draws", "value", f"must be >= 1, got {args.draws}")
    omegas = parse_omegas(args.hold, config)
    from tqdm import tqdm

    total = len(tasks) * args.draws * len(omegas)
    bar = tqdm(total=total, desc="hold omega", unit="trial", file=sys.stderr, dynamic_ncols=True, disable=None)

    def progress(o: HoldOutcome) -> None:
        bar.set_postfix(task=o.task, omega=f"{o.omega_rad_s:g}", walked=o.walked)
        bar.update(1)

    search = hold_search(robot, pattern, tasks, omegas, args.draws, args.seed, args.hold_from, args.start,
                         PushStiffnessConfig.from_yaml() if args.push_stiffness else None, posture, progress,
                         args.backend, args.workers, args.address)
    bar.close()
    aids = [name for name, on in (("push stiffness", args.push_stiffness), ("push posture", args.push_posture)) if on]
    print(f"walked of {args.draws} draws, omega_h held from the {args.hold_from} "
          f"(start {args.start}; aids: {', '.join(aids) or 'none'})")
    print("task  " + "  ".join(f"{w:>5g}" for w in omegas))
    for t in tasks:
        print(f"{t.number:>4}  " + "  ".join(f"{search.walked(t.number, w):>5d}" for w in omegas))
    if args.json is not None:
        doc: dict[str, Any] = {"hold_from": args.hold_from, "start": args.start, "seed": args.seed,
                               "push_stiffness": args.push_stiffness, "push_posture": args.push_posture,
                               "pattern": args.pattern, "robot": args.robot,
                               "durations_s": {str(t.number): t.duration_s for t in tasks}} | search.to_dict()
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(doc, indent=2), encoding="utf-8")
    return 0


def add_hold_options(s: argparse.ArgumentParser) -> None:
    s.add_argument("--hold", default=None, metavar="OMEGAS",
                   help="run the held-omega search instead of training: omega_h values (rad/s, e.g. 3.5,4.36,6), "
                        "each switched to once the push is sensed and held to the trial's end")
    s.add_argument("--draws", type=int, default=8, help="--hold: pushes drawn per task (default 8)")
    s.add_argument("--hold-from", choices=("touchdown", "push"), default="touchdown",
                   help="--hold: switch at the first touch-down with a force class (default), or the tick the "
                        "observer senses 10 N")
    s.add_argument("--start", choices=("nominal", "thesis"), default="nominal",
                   help="--hold: trials start at the pattern's omega_h (default), or at 5.1.2's classes "
                        "(forward tasks 3.5, backward 6.3 rad/s)")

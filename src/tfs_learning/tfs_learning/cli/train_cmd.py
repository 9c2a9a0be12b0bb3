"""``tfs train stride``: train the stride-frequency agent on the learning tasks of 5.1.2, in process.

Writes the policy (``--out``), the run's JSON (``--json``: ``trials``, ``tasks_met``,
``wall_time_s``, ``policy`` and every trial) and, next to the JSON, the learning curves (each
task's success over its trials, like figs 5.4-5.5). A progress bar on stderr shows trial, task,
steps and success rate; deterministic for ``--seed``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import shlex
import sys
from pathlib import Path

from mujoco_bridge.cli.argtypes import float_list, positive_float
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.runner import add_runner_options, check_runner_args
from tfs_controller.core.push_posture import push_posture_for
from tfs_controller.core.push_stiffness import PushStiffnessConfig
from tfs_learning.cli.stride_hold_cmd import add_hold_options, run_hold
from tfs_learning.core.stride_agent import StrideAgent, StrideAgentConfig
from tfs_learning.train_stride import TASKS, Task, TrainingRun, TrialRecord, train
from tfs_pattern_gen.core.pattern_file import load_pattern


def parse_tasks(text: str) -> tuple[int, ...]:
    """``1-6``, ``1,3,5`` or ``2``: task numbers of 5.1.2."""
    out: list[int] = []
    try:
        for part in text.split(","):
            lo, _, hi = part.partition("-")
            out.extend(range(int(lo), int(hi or lo) + 1))
    except ValueError as err:
        raise ConfigError("--tasks", "value", f"{text!r}: expected e.g. 1-6 or 1,3") from err
    if not out or any(not 1 <= n <= len(TASKS) for n in out):
        raise ConfigError("--tasks", "value", f"{text!r}: task numbers are 1-{len(TASKS)}")
    return tuple(sorted(set(out)))


def parse_durations(text: str | None) -> tuple[Task, ...]:
    """``--durations T1,...,T6`` (s): the six tasks with these push durations (default 5.1.2's)."""
    if text is None:
        return TASKS
    values = float_list(text, "--durations", "durations (s), e.g. 4,3,1.2,1.5,1,0.7")
    if len(values) != len(TASKS) or not all(math.isfinite(v) and v > 0.0 for v in values):
        raise ConfigError("--durations", "value", f"{text!r}: expected {len(TASKS)} positive durations (s), one a task")
    return tuple(dataclasses.replace(t, duration_s=v) for t, v in zip(TASKS, values, strict=True))


def plot_curves(run: TrainingRun, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tasks = sorted({t.task for t in run.trials})
    fig, axes = plt.subplots(len(tasks), 1, figsize=(7, 1.8 * len(tasks) + 0.5), sharex=True, squeeze=False)
    for ax, number in zip(axes[:, 0], tasks, strict=True):
        rows = [t for t in run.trials if t.task == number]
        ax.step([t.trial for t in rows], [float(t.success) for t in rows], where="mid")
        ax.set_ylim(-0.1, 1.1)
        ax.set_yticks([0, 1], ["fell", "walked"])
        ax.set_ylabel(f"task {number}")
    axes[-1, 0].set_xlabel("trial")
    fig.suptitle("stride agent: success per trial (figs 5.4-5.5)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _train(args: argparse.Namespace) -> int:
    if args.trials < 1:
        raise ConfigError("--trials", "value", f"must be >= 1, got {args.trials}")
    if args.batch < 1:
        raise ConfigError("--batch", "value", f"must be >= 1, got {args.batch}")
    check_runner_args(args.backend, args.workers, args.address)
    numbers = parse_tasks(args.tasks)
    all_tasks = parse_durations(args.durations)
    chosen = tuple(all_tasks[n - 1] for n in numbers)
    robot = load_robot(args.robot)
    pattern = load_pattern(args.pattern).pattern
    posture = None
    if args.push_posture:
        try:
            posture = push_posture_for(robot, args.pattern)
        except ValueError as err:
            raise ConfigError("--push-posture", "pattern", str(err)) from None
    config = StrideAgentConfig.from_yaml(args.config) if args.config else StrideAgentConfig.from_yaml()
    if args.hold is not None:
        return run_hold(args, robot, pattern, posture, chosen, config)
    if args.out is None:
        raise ConfigError("--out", "value", "a policy file is required (or --hold)")
    agent = StrideAgent(config, robot, pattern.omega_h_rad_s, args.step_length, seed=args.seed)
    from tqdm import tqdm

    bar = tqdm(total=args.trials, desc="train stride", unit="trial", file=sys.stderr, dynamic_ncols=True,
               disable=None)
    done: list[TrialRecord] = []

    def progress(rec: TrialRecord, met: int) -> None:
        done.append(rec)
        rate = sum(t.success for t in done) / len(done)
        bar.set_postfix(task=rec.task, steps=rec.steps, success=f"{rate:.0%}", met=f"{met}/{len(numbers)}")
        bar.update(1)
        if not bar.disable:
            return
        print(f"trial {rec.trial}: task {rec.task}, {rec.force_n:+.1f} N, {'walked' if rec.success else 'fell'}, "
              f"{rec.steps} steps; tasks met {met}/{len(numbers)}", file=sys.stderr, flush=True)

    run = train(robot, pattern, agent, args.trials, args.seed, chosen, progress,
                batch=args.batch, backend=args.backend, workers=args.workers, address=args.address,
                stiffness=PushStiffnessConfig.from_yaml() if args.push_stiffness else None, posture=posture)
    bar.close()
    command = (f"tfs train stride --tasks {args.tasks} --trials {args.trials} --seed {args.seed} --robot "
               f"{shlex.quote(args.robot)} --pattern {shlex.quote(args.pattern)} --step-length {args.step_length}"
               + (" --push-stiffness" if args.push_stiffness else "")
               + (" --push-posture" if args.push_posture else "")
               + (f" --config {shlex.quote(str(args.config))}" if args.config else "")
               + (f" --durations {args.durations}" if args.durations else ""))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    agent.save(args.out, {"command": command, "seed": args.seed, "trials": len(run.trials),
                          "tasks_met": run.tasks_met, "pattern": args.pattern, "push_stiffness": args.push_stiffness,
                          "push_posture": args.push_posture})
    doc = run.to_dict() | {"policy": str(args.out), "tasks": list(numbers), "seed": args.seed,
                           "durations_s": [t.duration_s for t in all_tasks]}
    print(f"tasks met: {run.tasks_met or 'none'} of {list(numbers)} after {len(run.trials)} trials, "
          f"{run.wall_time_s:.0f} s; policy {args.out}")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(doc, indent=2), encoding="utf-8")
        plot_curves(run, args.json.with_suffix(".png"))
    return 0 if set(run.tasks_met) == set(numbers) else 1


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("train", help="train a learning agent in process (stride: thesis 5.1.2; balance: 6.3, 7.2)")
    agents = p.add_subparsers(dest="agent", required=True, metavar="{stride,balance}")
    s = agents.add_parser("stride", help="the stride-frequency agent on the learning tasks of 5.1.2")
    s.add_argument("--tasks", default="1-6", help="learning tasks of 5.1.2 (default 1-6)")
    s.add_argument("--trials", type=int, default=120, help="at most this many trials (default 120)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--robot", default="nusbip")
    s.add_argument("--pattern", default="x_sym")
    s.add_argument("--step-length", type=positive_float, default=0.3, help="S of eq 5.5 (m, default 0.3)")
    s.add_argument("--durations", default=None, metavar="T1,...,T6",
                   help="the six tasks' push durations (s; default 5.1.2's 4.0,3.0,1.2,1.5,1.0,0.7)")
    s.add_argument("--config", type=Path, default=None, help="stride agent YAML (default the package's)")
    s.add_argument("--push-stiffness", action="store_true",
                   help="every trial walks with the push stiffness reflex (beyond the thesis; "
                        "tfs_controller/config/push_stiffness.yaml)")
    s.add_argument("--push-posture", action="store_true",
                   help="every trial walks each sensed push as its equivalent slope (beyond the thesis; "
                        "tfs_controller/config/push_posture.yaml)")
    s.add_argument("--out", type=Path, default=None, help="policy file to write (.npz; required unless --hold)")
    s.add_argument("--json", type=Path, default=None, help="run record; learning curves go next to it (.png)")
    s.add_argument("--batch", type=int, default=1,
                   help="trials run at once on copies of the agent, their updates replayed in order "
                        "(default 1: one at a time, as the thesis)")
    add_hold_options(s)
    add_runner_options(s, workers=True)
    s.set_defaults(func=_train)
    from tfs_learning.cli.train_balance_cmd import register_balance

    register_balance(agents)

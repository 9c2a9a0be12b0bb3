"""``tfs train balance``: train a frontal balance agent (thesis 6.3.1 strategy c1, 7.2 strategy phi).

Writes the policy (``--out``), the run's JSON (``--json``: ``trials``, ``trials_to_target``,
``best_steps``, ``wall_time_s``, ``policy`` and every trial) and, next to the JSON, the learning
curve (time walked against trial, figs 6.7 / 7.2) and the action against U = P0 + xi |v_y| at
the touch-downs of the walk that reached the target (figs 6.12 / 7.7). ``--prelearn`` runs the
pre-learning boundary search instead and prints (and with ``--json`` writes) its bounds.
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import sys
from pathlib import Path
from typing import Any

import numpy as np

from mujoco_bridge.cli.argtypes import finite_float, positive_float
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.robot import load_robot
from tfs_controller.cli.walk_cmd import heading_gain_arg
from tfs_controller.initial_state_3d import LateralStart
from tfs_learning.balance_prelearn import PrelearnState, prelearn
from tfs_learning.balance_runner import TARGET_STEPS, measure_target
from tfs_learning.core.balance_agent import OFF_RULES, STRATEGIES, BalanceAgent, BalanceAgentConfig, basic_action_of
from tfs_learning.train_balance import (
    BalanceTrainingRun,
    BalanceTrialRecord,
    FrozenCheck,
    check_too_short,
    train_balance,
)
from tfs_pattern_gen.core.pattern_file import load_pattern


class RefusedError(Exception):
    """A robot, pattern or config the balance agent cannot work with: one line, exit 2."""


def u_indicator(decisions: list[tuple[float, float, float]]) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(action, U, xi, r): U = P0 + xi |v_y| with xi (s) the weight that best correlates U with the
    action (figs 6.12, 7.7 name the relation, not xi)."""
    a = np.array([d[0] for d in decisions])
    p0 = np.array([d[1] for d in decisions])
    vy = np.abs(np.array([d[2] for d in decisions]))
    best = (0.0, 0.0)
    if a.size > 2 and np.ptp(a) > 0:
        for xi in np.linspace(0.0, 1.0, 101):
            u = p0 + xi * vy
            r = float(np.corrcoef(u, a)[0, 1]) if np.ptp(u) > 0 else 0.0
            if abs(r) > abs(best[1]):
                best = (float(xi), r)
    return a, p0 + best[0] * vy, best[0], best[1]


def plot_run(run: BalanceTrainingRun, strategy: str, path: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot([t.trial for t in run.trials], [t.time_walked_s for t in run.trials], marker=".")
    ax.set_xlabel("trial")
    ax.set_ylabel("time walked (s)")
    ax.set_title(f"balance agent ({strategy}): learning profile (figs 6.7, 7.2)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    out = [path]
    if run.decisions:
        a, u, xi, r = u_indicator(run.decisions)
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.scatter(u, a, s=12)
        ax.set_xlabel(f"U = P0 + {xi:.2f} |v_y| at touch-down (m)")
        ax.set_ylabel("d c1 (rad)" if strategy == "c1" else "phi")
        ax.set_title(f"action against U (figs 6.12, 7.7), r = {r:.2f}")
        fig.tight_layout()
        action_path = path.with_name(path.stem + "_action_u.png")
        fig.savefig(action_path, dpi=100)
        plt.close(fig)
        out.append(action_path)
    return out


def agent_config(strategy: str, args: argparse.Namespace) -> BalanceAgentConfig:
    """The strategy's agent config (``--config``, else the package's), with ``--q-init`` when given."""
    config = BalanceAgentConfig.for_strategy(strategy, args.config)
    if args.q_init is not None:
        config = BalanceAgentConfig(**{**vars(config), "q_init": args.q_init})
    if args.off_rule is not None:
        config = BalanceAgentConfig(**{**vars(config), "off_rule": args.off_rule})
    return config


class TrialProgress:
    """The training's progress bar on stderr (a line a trial when stderr is no terminal)."""

    def __init__(self, trials: int, desc: str, reached: str, show_best: bool) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=trials, desc=desc, unit="trial", file=sys.stderr, dynamic_ncols=True, disable=None)
        self.reached, self.show_best, self.best = reached, show_best, 0

    def __call__(self, rec: BalanceTrialRecord) -> None:
        self.best = max(self.best, rec.steps)
        best = {"best": self.best} if self.show_best else {}
        self.bar.set_postfix(steps=rec.steps, **best, walked=f"{rec.time_walked_s:.1f}s")
        self.bar.update(1)
        if self.bar.disable:
            print(f"trial {rec.trial}: {rec.steps} steps, {rec.time_walked_s:.1f} s "
                  f"({rec.fall_reason or self.reached})" + (f"; best {self.best}" if self.show_best else ""),
                  file=sys.stderr, flush=True)

    def close(self) -> None:
        self.bar.close()


def _setup(args: argparse.Namespace) -> tuple[Any, ...]:
    if args.trials < 1:
        raise ConfigError("--trials", "value", f"must be >= 1, got {args.trials}")
    if args.target_steps < 2:
        raise ConfigError("--target-steps", "value", f"must be >= 2, got {args.target_steps}")
    robot = load_robot(args.robot)
    pf = load_pattern(args.pattern)
    try:
        pf.check_robot(robot.name, robot.is_3d)
        config = agent_config(args.strategy, args)
    except ValueError as err:
        if isinstance(err, ConfigError):
            raise
        raise RefusedError(str(err)) from err
    if not robot.is_3d:
        raise RefusedError(f"robot {robot.name} is planar: the balance agents need a 3D robot")
    basic = pf.frontal
    if args.strategy == "c1" and (basic is None or getattr(basic, "halves", None) is None):
        raise RefusedError(f"pattern {pf.name} has no eq 6.11 frontal (c1, R1, c2): "
                         "make one with `tfs frontal`")
    if args.strategy == "phi" and getattr(basic, "damping", None) is None:
        raise RefusedError(f"pattern {pf.name} has no damping frontal reference "
                         "(frontal: damping: ...) for the phi strategy")
    v0 = args.v0 if args.v0 is not None else float(pf.meta.get("start_v0_mps", 0.3))
    return robot, pf, config, basic, v0, LateralStart.from_pattern_meta(pf.meta)


def _train(args: argparse.Namespace) -> int:
    robot, pf, config, basic, v0, lateral = _setup(args)
    if args.check_spread is not None and args.check_s is None:
        raise ConfigError("--check-spread", "value", "needs --check-s (the learning-off walk it measures)")
    too_short = check_too_short(pf.pattern, args.target_steps, args.check_s)
    if too_short:  # before the target's walk, which train_balance would refuse after it
        raise ConfigError("--check-s", "value", too_short)
    target = measure_target(robot, pf.pattern, basic, v0, lateral, strategy=args.strategy,
                            heading_gain=args.heading_gain)
    print(f"basic pattern's touch-down state (the target): theta_b {target[0]:+.4f} rad, "
          f"theta_dot_b {target[1]:+.4f} rad/s")
    if args.prelearn:
        return _prelearn(args, robot, pf, config, basic, v0, target, lateral)
    agent = BalanceAgent(config, robot.name, pf.name, target, seed=args.seed,
                         basic_action=basic_action_of(args.strategy, basic))
    progress = TrialProgress(args.trials, f"train balance {args.strategy}", "target reached", show_best=True)

    def on_check(c: FrozenCheck) -> None:
        spread = "" if c.lateral_spread is None else f", lateral spread {100 * c.lateral_spread:.1f} %"
        progress.bar.write(f"check after trial {c.trial}, learning off: {c.steps} steps, {c.time_walked_s:.1f} s "
                           f"({c.fall_reason or 'walked through'}{spread}; {'passed' if c.passed else 'failed'}; "
                           f"{c.wall_s:.0f} s)", file=sys.stderr)

    run = train_balance(robot, pf.pattern, basic, agent, v0, args.trials, lateral, target_steps=args.target_steps,
                        progress=progress, heading_gain=args.heading_gain, check_s=args.check_s, on_check=on_check,
                        max_spread=args.check_spread)
    progress.close()
    command = (f"tfs train balance --robot {shlex.quote(args.robot)} --pattern {shlex.quote(args.pattern)} "
               f"--strategy {args.strategy} --trials {args.trials} --target-steps {args.target_steps} "
               f"--seed {args.seed}" + ("" if args.v0 is None else f" --v0 {args.v0}")
               + ("" if args.q_init is None else f" --q-init {args.q_init}")
               + ("" if not args.heading_gain else f" --heading-gain {args.heading_gain:g}")
               + ("" if args.check_s is None else f" --check-s {args.check_s:g}")
               + ("" if args.check_spread is None else f" --check-spread {args.check_spread:g}")
               + ("" if args.off_rule is None else f" --off-rule {args.off_rule}"))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    agent.save(args.out, {"command": command, "seed": args.seed, "trials": len(run.trials),
                          "trials_to_target": run.trials_to_target, "v0_mps": v0,
                          "heading_gain": args.heading_gain} | run.check_summary())
    reached = (f"reached {args.target_steps} steps at trial {run.trials_to_target}" if run.trials_to_target
               else f"did not reach {args.target_steps} steps in {len(run.trials)} trials (best {run.best_steps})")
    if args.check_s is not None:
        checked = run.checked
        reached += (f"; learning off it walked {args.check_s:g} s ({checked.steps} steps) after trial {checked.trial}"
                    if checked else f"; no check of {len(run.checks)} passed ({args.check_s:g} s learning off"
                    + ("" if args.check_spread is None else f", spread within {args.check_spread:g}") + ")")
    print(f"{reached}, {run.wall_time_s:.0f} s; policy {args.out}")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        doc = run.to_dict() | {"policy": str(args.out), "strategy": args.strategy, "seed": args.seed,
                               "robot": robot.name, "pattern": pf.name, "target": list(target), "command": command,
                               "heading_gain": args.heading_gain}
        if run.decisions:
            _, _, xi, r = u_indicator(run.decisions)
            doc["action_u"] = {"xi_s": xi, "correlation": r}
        args.json.write_text(json.dumps(doc, indent=2), encoding="utf-8")
        for p in plot_run(run, args.strategy, args.json.with_suffix(".png")):
            print(f"plot: {p}")
    return 0 if run.done else 1


def _prelearn(args: argparse.Namespace, robot: Any, pf: Any, config: BalanceAgentConfig, basic: Any, v0: float,
              target: tuple[float, float], lateral: LateralStart | None) -> int:
    def progress(s: PrelearnState) -> None:
        print(f"state d_theta {s.d_theta_rad:+.4f} rad, d_theta_dot {s.d_theta_dot_rad_s:+.3f} rad/s: "
              f"{s.surviving_actions} of {config.actions().size} actions walk on"
              + ("" if s.best_action is None else f", best {s.best_action:+.3f}"), file=sys.stderr, flush=True)

    result = prelearn(robot, pf.pattern, basic, config, target, v0, lateral, states=args.states, progress=progress,
                      heading_gain=args.heading_gain)
    b_theta, b_rate = result.bounds()
    ok = sum(s.walked_on for s in result.states)
    print(f"pre-learning: {len(result.states)} states ({ok} walked on, {len(result.states) - ok} failed, "
          f"{result.restarts} restarts)")
    if math.isnan(b_theta):
        print("bounds: none yet, no state was walked 3 steps beyond (collect more with --states)")
    else:
        print(f"bounds: |d theta| < {b_theta:.4f} rad, |d theta_dot| < {b_rate:.4f} rad/s "
              f"(the thesis's HOAP-I: 0.01, 0.2)")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        b_theta_doc, b_rate_doc = (None, None) if math.isnan(b_theta) else (b_theta, b_rate)
        args.json.write_text(json.dumps({"bound_theta_rad": b_theta_doc, "bound_theta_dot_rad_s": b_rate_doc,
                                         "target": list(target), "restarts": result.restarts,
                                         "states": [vars(s) for s in result.states]}, indent=2), encoding="utf-8")
    return 0


def register_balance(agents: argparse._SubParsersAction) -> None:
    b = agents.add_parser("balance", help="a frontal balance agent on a 3D robot (6.3.1: c1; 7.2: phi)")
    b.add_argument("--robot", default="hoap1")
    b.add_argument("--pattern", default="hoap1_basic", help="basic pattern (3D, with its frontal reference)")
    b.add_argument("--strategy", choices=STRATEGIES, default="c1")
    b.add_argument("--trials", type=int, default=252, help="at most this many trials (default 252, the thesis's)")
    b.add_argument("--target-steps", type=int, default=TARGET_STEPS, help="stop at a walk this long (default 50)")
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--v0", type=finite_float, default=None, help="start speed, m/s (default the pattern's)")
    b.add_argument("--config", type=Path, default=None, help="balance agent YAML (default the package's)")
    b.add_argument("--q-init", type=finite_float, default=None, metavar="Q",
                   help="Q of untried actions (default the config's 0: fully optimistic; below 0, e.g. -0.05: "
                        "satisficing, an action paying more than Q is kept)")
    b.add_argument("--heading-gain", type=heading_gain_arg, default=0.0, metavar="G",
                   help="the controller's heading hold in every trial (as tfs walk --heading-gain; default 0: "
                        "eq 6.7); kept in the policy file")
    b.add_argument("--off-rule", choices=OFF_RULES, default=None,
                   help="the trained policy's choice with learning off (default the config's best_known: the best "
                        "known action; basic_unless_better: the basic action unless it is known there and another "
                        "known one pays more); kept in the policy file")
    b.add_argument("--check-s", type=positive_float, default=None, metavar="S",
                   help="beyond the thesis: every trial walks up to S s, and one that walks it through is "
                        "checked with learning off for S s; training stops at the first check that passes (no fall) "
                        "(trials_to_target stays the first trial of --target-steps steps)")
    b.add_argument("--check-spread", type=positive_float, default=None, metavar="F",
                   help="with --check-s: a check passes only when its lateral motion is periodic too, "
                        "touchdown_lateral_speed_spread (tfs walk's) within F, e.g. 0.1")
    b.add_argument("--out", type=Path, default=None, help="policy file to write (.npz; required unless --prelearn)")
    b.add_argument("--json", type=Path, default=None, help="run record; plots go next to it (.png)")
    b.add_argument("--scenario", default=None, metavar="SCENARIO",
                   help="a variable-speed scenario (speed_stages): train one agent per basic pattern in the "
                        "scenario's walk (thesis 6.4, 7.3); --out is then a directory of policies (robot, pattern, "
                        "strategy and heading gain from the scenario)")
    b.add_argument("--prelearn", action="store_true", help="run the pre-learning boundary search instead")
    b.add_argument("--states", type=int, default=50, help="pre-learning: states to collect (default 50)")
    b.set_defaults(func=_balance)


def _balance(args: argparse.Namespace) -> int:
    if args.out is None and not args.prelearn:
        raise ConfigError("--out", "value", "a policy file is required (or --prelearn)")
    try:
        if args.scenario is not None:
            from tfs_learning.cli.train_stages_cmd import train_scenario

            for flag, value in (("--check-s", args.check_s), ("--check-spread", args.check_spread),
                                ("--prelearn", args.prelearn or None)):
                if value is not None:  # the scenario's training walks each trial through, unchecked
                    raise ConfigError(flag, "value", "not with --scenario (its trials walk the scenario through, "
                                                     "with no learning-off check or pre-learning)")

            return train_scenario(args)
        return _train(args)
    except RefusedError as err:
        print(f"tfs train balance: {err}", file=sys.stderr)
        return 2

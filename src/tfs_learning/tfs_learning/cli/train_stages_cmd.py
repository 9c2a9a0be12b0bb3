"""``tfs train balance --scenario S --out DIR``: the agents of a variable-speed scenario, trained in it
(``tfs_learning.train_stages``). Writes one policy per basic pattern into DIR (the names ``tfs walk``
looks for: ``{robot}_{pattern}_{strategy}.npz``), the run's JSON and the learning profile beside it."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.scenario import load_scenario
from tfs_controller.initial_state_3d import LateralStart
from tfs_learning.balance_runner import Stage, load_stages, policy_file, strategy_of
from tfs_learning.core.balance_agent import BalanceAgent, basic_action_of
from tfs_learning.train_stages import stage_targets, train_stages
from tfs_pattern_gen.core.pattern_file import load_pattern


def train_scenario(args: argparse.Namespace) -> int:
    from tfs_learning.cli.train_balance_cmd import RefusedError, TrialProgress, agent_config, plot_run

    sc = load_scenario(args.scenario)
    if not sc.speed_stages or sc.pattern is None:
        raise RefusedError(f"scenario {sc.name} has no speed_stages: train its pattern with --pattern")
    robot, pf = load_robot(sc.robot), load_pattern(sc.pattern)
    try:
        pf.check_robot(robot.name, robot.is_3d)
        strategy = strategy_of(pf.frontal)
        config = agent_config(strategy, args)
        later = load_stages(robot.name, strategy, sc.speed_stages, agents=False)
    except ValueError as err:
        raise RefusedError(str(err)) from err
    first = Stage(0, pf.name, pf.pattern, pf.frontal)
    v0 = sc.v0_mps if sc.v0_mps is not None else float(pf.meta.get("start_v0_mps", 0.3))
    lateral = LateralStart(*sc.lateral) if sc.lateral is not None else LateralStart.from_pattern_meta(pf.meta)
    heading = sc.heading_gain
    targets = stage_targets(robot, first, later, v0, lateral, sc.duration_s, heading, strategy)
    for name, (th, thd) in targets.items():
        print(f"{name}: touch-down state (the target) theta_b {th:+.4f} rad, theta_dot_b {thd:+.4f} rad/s")
    stages = [first, *later]
    for i, st in enumerate(stages):
        st.agent = BalanceAgent(config, robot.name, st.name, targets[st.name], seed=args.seed + i,
                                basic_action=basic_action_of(strategy, st.basic))
    progress = TrialProgress(args.trials, f"train balance {sc.name}", "walked through", show_best=False)
    run = train_stages(robot, first, later, v0, lateral, sc.duration_s, args.trials, heading, strategy, progress)
    progress.close()
    command = (f"tfs train balance --scenario {sc.name} --trials {args.trials} --seed {args.seed}"
               + ("" if args.q_init is None else f" --q-init {args.q_init}")
               + ("" if args.off_rule is None else f" --off-rule {args.off_rule}"))
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for st in stages:
        assert st.agent is not None
        path = policy_file(out, robot.name, st.name, strategy)
        st.agent.save(path, {"command": command, "seed": args.seed, "trials": len(run.trials),
                             "trials_to_target": run.trials_to_target, "v0_mps": v0, "heading_gain": heading,
                             "scenario": sc.name})
        written.append(str(path))
    reached = (f"walked the {sc.duration_s:g} s at trial {run.trials_to_target}" if run.trials_to_target
               else f"did not walk the {sc.duration_s:g} s in {len(run.trials)} trials (best {run.best_steps} steps)")
    print(f"{reached}, {run.wall_time_s:.0f} s; policies in {out}")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        doc = run.to_dict() | {"policy": written, "strategy": strategy, "seed": args.seed, "robot": robot.name,
                               "scenario": sc.name, "targets": {k: list(v) for k, v in targets.items()},
                               "command": command, "heading_gain": heading}
        args.json.write_text(json.dumps(doc, indent=2), encoding="utf-8")
        for p in plot_run(run, strategy, args.json.with_suffix(".png")):
            print(f"plot: {p}")
    return 0 if run.trials_to_target is not None else 1

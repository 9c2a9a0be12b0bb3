"""``tfs soak [--minutes 30]``: the walking graph for a long while, recorded, its nodes' memory
and its bag checked (mujoco_bridge.soak); a report in ``--out``."""

from __future__ import annotations

import argparse
import json
import sys
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from mujoco_bridge.cli.argtypes import positive_float
from mujoco_bridge.cli.launch_cmd import launch_scenario
from mujoco_bridge.core.scenario import load_scenario


def _report_md(r: dict[str, Any]) -> str:
    lines = [f"# Soak: {r['minutes']:g} min of simulated walking", "",
             f"Command: `{r['command']}`; wall {r['wall_time_s']:.0f} s, real-time factor "
             f"{r['real_time_factor']:.3f}, late commands {r['late_commands']} (slowest state-to-command round trip "
             f"{r['slowest_round_trip_ms']:.1f} ms), bag {r['bag_mb']:.0f} MB "
             f"({r['bag_mb_per_sim_minute']:.1f} MB per simulated minute).", "",
             "| node | RSS at minute 2 (MB) | at the end (MB) | limit (MB) | ok |", "|---|---|---|---|---|"]
    for node, v in sorted(r["rss"].items()):
        lines.append(f"| {node} | {v['minute2_mb']} | {v['end_mb']} | {v['limit_mb']} | {v['ok']} |")
    lines += ["", f"Per-tick topics: {r['per_tick_min_share_pct']:.2f} % at least. Readers: rosbags "
              f"{r['readers']['rosbags_messages']} messages, mcap {r['readers']['mcap_messages']} "
              f"(same per topic: {r['readers']['same_counts']}). Analysis: {r['analysis']}.", "",
              f"Verdict: {'PASS' if r['ok'] else 'FAIL'} ({', '.join(r['failed']) or 'every check'})"]
    return "\n".join(lines) + "\n"


def _plot(samples: list[dict[str, Any]], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for node in sorted({n for s in samples for n in s["rss_mb"]}):
        pts = [(s["wall_s"] / 60, s["rss_mb"][node]) for s in samples if node in s["rss_mb"]]
        a.plot(*zip(*pts, strict=True), marker=".", label=node)
    a.set_ylabel("RSS (MB)")
    a.legend(fontsize=8)
    b.plot([s["wall_s"] / 60 for s in samples], [s["bag_mb"] for s in samples], marker=".")
    b.set_ylabel("bag (MB)")
    b.set_xlabel("wall time (min)")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def _run(args: argparse.Namespace) -> int:
    from mujoco_bridge.analysis.report import analyze
    from mujoco_bridge.run_summary import TICK_TOPICS, summarize
    from mujoco_bridge.soak import Sampler, read_every_message, rss_verdict

    out = args.out or Path("soak") / datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    out.mkdir(parents=True, exist_ok=True)
    bag = out / "bag"
    duration = args.minutes * 60.0
    sc = load_scenario("walk")
    import dataclasses

    sc = dataclasses.replace(sc, duration_s=duration)
    sampler = Sampler(args.sample_s, bag)
    result, bag = launch_scenario(sc, bag, monitor=sampler)
    if result.exit_code != 0:
        print(f"tfs soak: the graph failed (exit {result.exit_code}); bag so far: {bag}", file=sys.stderr)
        return 1
    summary = summarize(bag, duration)
    shares = [summary["topics"][t]["ratio"] for t in TICK_TOPICS]
    readers = read_every_message(bag)
    try:
        gait = analyze(bag, out / "analysis", make_plots=False).summary
        analysis = f"{gait['steps']} steps, fell {gait['fell']}"
        walked = not gait["fell"]
    except Exception as err:
        analysis, walked = f"failed: {err}", False
    rss = rss_verdict(sampler.samples)
    bag_mb = sampler.samples[-1].bag_mb if sampler.samples else 0.0
    checks = {"rss": bool(rss) and all(v["ok"] for v in rss.values()), "per_tick_100pct": min(shares) >= 1.0,
              "no_late_commands": summary["late_commands"] == 0,
              "readers_agree": readers["same_counts"] and readers["topics_decoded_by_mcap"] == readers["topics"],
              "analysis": walked}
    report = {"minutes": args.minutes, "command": " ".join(["tfs", "soak", *sys.argv[2:]]),
              "wall_time_s": result.wall_time_s, "real_time_factor": summary["real_time_factor"],
              "late_commands": summary["late_commands"],
              "slowest_round_trip_ms": summary["slowest_round_trip_ms"], "bag": str(bag), "bag_mb": bag_mb,
              "bag_mb_per_sim_minute": bag_mb / args.minutes, "per_tick_min_share_pct": 100 * min(shares),
              "rss": rss, "readers": readers, "analysis": analysis,
              "samples": [dataclasses.asdict(s) for s in sampler.samples],
              "failed": [k for k, ok in checks.items() if not ok]}
    report["ok"] = not report["failed"]
    (out / "soak.json").write_text(json.dumps(report, indent=2))
    (out / "soak.md").write_text(_report_md(report))
    _plot(report["samples"], out / "soak_rss.png")
    print(_report_md(report), end="")
    print(f"report: {out / 'soak.md'}")
    return 0 if report["ok"] else 1


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("soak", help="the walking graph for a long run: nodes' memory, bag completeness, readers")
    p.add_argument("--minutes", type=positive_float, default=30.0, help="simulated minutes (default 30)")
    p.add_argument("--sample-s", type=positive_float, default=60.0, help="wall seconds between RSS samples")
    p.add_argument("--out", type=Path, help="report directory (default soak/<UTC time>)")
    p.set_defaults(func=_run)

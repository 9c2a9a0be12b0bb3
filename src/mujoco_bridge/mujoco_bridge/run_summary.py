"""What a recorded graph run holds, against what it should: computed from the bag alone."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mujoco_bridge.bag.reader import bag_info, open_messages

# Topics the bridge publishes once per control tick (ground truth: every Nth tick).
TICK_TOPICS = ("/clock", "/joint_states", "/imu", "/foot_contacts")
GROUND_TRUTH_TOPICS = (
    "/left_foot/wrench", "/right_foot/wrench", "/ground_truth/odom", "/ground_truth/com", "/ground_truth/push",
)
COMMAND_TOPICS = ("/joint_commands",)


def bridge_report(bag: Path | str) -> dict[str, str]:
    """The newest /diagnostics status of the bridge in the bag (rates, late commands, RTF)."""
    last: dict[str, str] = {}
    for _topic, _type, _t, msg in open_messages(bag, ["/diagnostics"]):
        for status in msg.status:  # type: ignore[attr-defined]
            if status.name.startswith("mujoco_bridge"):
                last = {kv.key: kv.value for kv in status.values}
    return last


def summarize(bag: Path | str, duration_s: float | None, control_rate_hz: float | None = None,
              ground_truth_decimation: int = 1) -> dict[str, Any]:
    """Counts per topic and their share of the count expected for ``duration_s`` (None: up to
    the last recorded tick, for a run that ended early: a fall, a fault)."""
    info = bag_info(bag)
    report = bridge_report(bag)
    rate = control_rate_hz or float(report.get("control_rate_hz", "1000"))
    if duration_s is None:
        duration_s = info["duration_ns"] * 1e-9
    ticks = round(duration_s * rate) + 1  # the state of tick 0 and of every tick after
    expected = {t: ticks for t in TICK_TOPICS}
    expected.update({t: ticks for t in COMMAND_TOPICS})  # the last state is answered too, unused
    expected.update({t: (ticks - 1) // ground_truth_decimation + 1 for t in GROUND_TRUTH_TOPICS})
    counts = {t["name"]: t["count"] for t in info["topics"]}
    topics = {
        name: {"count": counts.get(name, 0), "expected": n, "ratio": counts.get(name, 0) / n if n else 0.0}
        for name, n in expected.items()
    }
    for name, count in counts.items():
        topics.setdefault(name, {"count": count, "expected": None, "ratio": None})
    return {
        "bag": info["path"],
        "sim_time_s": info["duration_ns"] * 1e-9,
        "control_rate_hz": rate,
        "real_time_factor": float(report.get("real_time_factor", "nan")),
        "late_commands": int(report.get("late_commands", "-1")),
        "slowest_round_trip_ms": float(report.get("slowest_round_trip_ms", "nan")),
        "rejected_commands": int(report.get("rejected_commands", "-1")),
        "mujoco_warnings": int(report.get("mujoco_warnings", "-1")),
        "topics": topics,
        "complete": all(v["ratio"] >= 0.99 for v in topics.values() if v["expected"]),
    }


def format_summary(s: dict[str, Any]) -> str:
    lines = [
        f"bag: {s['bag']}",
        f"simulated {s['sim_time_s']:.3f} s at {s['control_rate_hz']:.0f} Hz control, lockstep real-time factor "
        f"{s['real_time_factor']:.3f}, late commands {s['late_commands']}, rejected commands "
        f"{s['rejected_commands']}, MuJoCo warnings {s['mujoco_warnings']}",
        f"{'topic':<24}{'messages':>10}{'expected':>10}{'share':>9}",
    ]
    for name, t in sorted(s["topics"].items()):
        exp = "" if t["expected"] is None else str(t["expected"])
        share = "" if t["ratio"] is None else f"{100 * t['ratio']:.1f}%"
        lines.append(f"{name:<24}{t['count']:>10}{exp:>10}{share:>9}")
    lines.append("complete: every per-tick topic holds >= 99% of its messages" if s["complete"]
                 else "INCOMPLETE: a per-tick topic holds < 99% of its messages")
    return "\n".join(lines)

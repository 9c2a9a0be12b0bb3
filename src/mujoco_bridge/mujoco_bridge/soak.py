"""A long recorded run of the walking graph, watched (``tfs soak``, ``make soak``).

While the graph walks, every node's resident memory (``/proc/PID/status`` VmRSS) and the bag's
size are sampled every ``sample_period_s`` of wall time. After it: the bag's per-tick topics
against the ticks the run had, both readers (rosbags and the mcap ROS 2 decoder) over every
message, and the analysis a user runs (``tfs analyze``). The verdict's limits are the issue's:
every node's RSS at the end within +10 % (or +20 MB) of its value at minute 2 of wall time,
per-tick topics 100 %, no late command.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mujoco_bridge.launcher import Launcher

RSS_BASE_WALL_S = 120.0  # "minute 2": startup and the first allocations are over
RSS_GROWTH_FRACTION = 0.10
RSS_GROWTH_MB = 20.0


def rss_mb(pid: int) -> float | None:
    """Resident set size of a live process (MB), None once it is gone."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except (OSError, ValueError):
        return None
    return None


def dir_mb(path: Path) -> float:
    return sum(f.stat().st_size for f in path.glob("*") if f.is_file()) / 1e6 if path.is_dir() else 0.0


@dataclass
class Sample:
    wall_s: float
    rss_mb: dict[str, float]
    bag_mb: float


@dataclass
class Sampler:
    """The launcher's monitor: one Sample now and every ``period_s`` until the run is over."""

    period_s: float
    bag_dir: Path
    samples: list[Sample] = field(default_factory=list)

    def __call__(self, launcher: Launcher) -> None:
        t0 = time.monotonic()
        while True:
            rss = {n.spec.name: r for n in launcher.running if (r := rss_mb(n.process.pid)) is not None}
            if rss:
                self.samples.append(Sample(round(time.monotonic() - t0, 1), rss, round(dir_mb(self.bag_dir), 3)))
            if launcher.done.wait(self.period_s):
                return


def rss_verdict(samples: list[Sample]) -> dict[str, dict[str, Any]]:
    """Per node: RSS at minute 2 (the first sample from RSS_BASE_WALL_S on; half-way through a run of
    less than twice that wall time, as a short soak faster than real time is), at the end, and ok."""
    out: dict[str, dict[str, Any]] = {}
    if not samples:
        return out
    base_s = min(RSS_BASE_WALL_S, samples[-1].wall_s / 2)
    base = next((s for s in samples if s.wall_s >= base_s), None)
    if base is None:
        return out
    end = samples[-1]
    for node, start in base.rss_mb.items():
        last = next((s.rss_mb[node] for s in reversed(samples) if node in s.rss_mb), start)
        limit = max(start * (1.0 + RSS_GROWTH_FRACTION), start + RSS_GROWTH_MB)
        out[node] = {"minute2_mb": round(start, 1), "end_mb": round(last, 1), "limit_mb": round(limit, 1),
                     "end_wall_s": end.wall_s, "ok": last <= limit}
    return out


def read_every_message(bag: Path) -> dict[str, Any]:
    """Count every message with both readers and decode each topic's first and last one with both
    (decoding all of a 30 min bag would take longer than the run)."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.highlevel import AnyReader

    counts: dict[str, int] = {}
    ends: dict[str, list[Any]] = {}
    with AnyReader([bag]) as reader:
        for conn, _t, raw in reader.messages():
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            first_last = ends.setdefault(conn.topic, [None, None])
            if first_last[0] is None:
                first_last[0] = (conn, raw)
            first_last[1] = (conn, raw)
        for pair in ends.values():
            for conn, raw in pair:
                reader.deserialize(raw, conn.msgtype)
    mcap_counts: dict[str, int] = {}
    last: dict[str, tuple[Any, Any, bytes]] = {}
    decoded: set[str] = set()
    factory = DecoderFactory()
    with next(bag.glob("*.mcap")).open("rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
            topic = channel.topic
            if topic not in mcap_counts:  # the first one, decoded
                decoder = factory.decoder_for(channel.message_encoding, schema)
                if decoder is not None:
                    decoder(message.data)
                    decoded.add(topic)
            mcap_counts[topic] = mcap_counts.get(topic, 0) + 1
            last[topic] = (schema, channel, message.data)
    for topic, (schema, channel, data) in last.items():  # and the last one
        decoder = factory.decoder_for(channel.message_encoding, schema)
        if decoder is None:
            decoded.discard(topic)
        else:
            decoder(data)
    return {"rosbags_messages": sum(counts.values()), "mcap_messages": sum(mcap_counts.values()),
            "same_counts": counts == mcap_counts, "topics_decoded_by_mcap": len(decoded),
            "topics": len(counts)}

"""The bag written in the bridge's process (the default) against the recorder as a process of its own
(``--recorder-process``), on the same lockstep episode: the same messages, read by both readers,
and the same summaries (issue #15: bags of the new path are byte-compatible)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from mujoco_bridge.bag import open_messages
from mujoco_bridge.run_summary import TICK_TOPICS, summarize

DURATION_S = "4"


def _walk(tmp_path: Path, name: str, *extra: str) -> tuple[dict, Path]:
    bag, out = tmp_path / name, tmp_path / f"{name}.json"
    # No supervisor: its decisions reach the pattern generator after a wall-time round trip, so
    # which tick they land on varies between runs; without it the lockstep episode is exact.
    run = tfs("walk", "--mode", "graph", "--no-supervisor", "--duration", DURATION_S, "--bag", str(bag),
              "--json", str(out), *extra, timeout_s=240)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return json.loads(out.read_text()), bag


def _decoded_by_mcap(bag: Path) -> dict[str, int]:
    counts: dict[str, int] = {}
    with next(bag.glob("*.mcap")).open("rb") as fh:
        for _schema, channel, _msg, _decoded in make_reader(fh, decoder_factories=[DecoderFactory()]) \
                .iter_decoded_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return counts


def test_the_bag_written_in_the_bridge_process_equals_the_recorder_process_one(tmp_path: Path) -> None:
    direct, direct_bag = _walk(tmp_path, "direct")
    apart, apart_bag = _walk(tmp_path, "apart", "--recorder-process")
    for key in ("steps", "fell", "sim_time_s", "distance_m", "mean_speed_mps", "step_length_m"):
        assert direct[key] == pytest.approx(apart[key], rel=1e-9), key
    ours, theirs = summarize(direct_bag, None)["topics"], summarize(apart_bag, None)["topics"]
    for name in TICK_TOPICS:
        assert ours[name]["count"] == theirs[name]["count"] == ours[name]["expected"], name
    # Every message decodes with both readers, the same number per topic.
    by_rosbags: dict[str, int] = {}
    for topic, _type, _t, _msg in open_messages(direct_bag):
        by_rosbags[topic] = by_rosbags.get(topic, 0) + 1
    assert by_rosbags == _decoded_by_mcap(direct_bag)
    assert by_rosbags["/tf"] == sum(1 for t, *_ in open_messages(apart_bag) if t == "/tf")
    # The per-tick payloads of the two paths are the same bytes, tick by tick.
    for topic in ("/joint_states", "/imu", "/joint_commands", "/ground_truth/odom"):
        a = [raw for t, raw in _raw(direct_bag) if t == topic]
        b = [raw for t, raw in _raw(apart_bag) if t == topic]
        assert a == b, topic


def _raw(bag: Path) -> list[tuple[str, bytes]]:
    out = []
    with next(bag.glob("*.mcap")).open("rb") as fh:
        for _schema, channel, msg in make_reader(fh).iter_messages(log_time_order=True):
            out.append((channel.topic, bytes(msg.data)))
    return out

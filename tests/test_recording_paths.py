"""The bag written in the bridge's process (the default) against the recorder as a process of its own
(``--recorder-process``), on the same lockstep episode: the same messages, read by both readers,
and the same summaries (issue #15: bags of the new path are byte-compatible)."""

from __future__ import annotations

import json
import struct
from pathlib import Path

import pytest
from graph_harness import tfs
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from mujoco_bridge.bag import open_messages
from mujoco_bridge.run_summary import GROUND_TRUTH_TOPICS, TICK_TOPICS, summarize

DURATION_S = "4"
BRIDGE_TOPICS = (*TICK_TOPICS, *GROUND_TRUTH_TOPICS)  # made by the bridge from the simulation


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
    # Per tick, each per-tick topic's payload is the same bytes in both bags. (A state re-sent while
    # tick 0 waits for the controller's first command, a wall-time matter, is an extra copy of the
    # same stamp and bytes: compared by stamp.)
    ours, theirs = _by_stamp(direct_bag), _by_stamp(apart_bag)
    expected = summarize(direct_bag, None)["topics"]
    for name in BRIDGE_TOPICS:
        assert len(ours[name]) == expected[name]["expected"], name
        assert ours[name] == theirs[name], name
    # The commands: one for every tick in both (the controller answers a re-sent state again).
    assert ours["/joint_commands"].keys() == theirs["/joint_commands"].keys()
    assert len(ours["/joint_commands"]) == expected["/joint_commands"]["expected"]
    # Every message decodes with both readers, the same number per topic.
    by_rosbags: dict[str, int] = {}
    for topic, _type, _t, _msg in open_messages(direct_bag):
        by_rosbags[topic] = by_rosbags.get(topic, 0) + 1
    assert by_rosbags == _decoded_by_mcap(direct_bag)
    assert by_rosbags["/tf"] == sum(1 for t, *_ in open_messages(apart_bag) if t == "/tf")


def _by_stamp(bag: Path) -> dict[str, dict[int, bytes]]:
    """Each per-tick topic's payloads by their stamp (the header's, or /clock's own: both at offset 4)."""
    out: dict[str, dict[int, bytes]] = {name: {} for name in (*BRIDGE_TOPICS, "/joint_commands")}
    with next(bag.glob("*.mcap")).open("rb") as fh:
        for _schema, channel, msg in make_reader(fh).iter_messages(topics=list(out)):
            sec, nsec = struct.unpack_from("<iI", msg.data, 4)
            out[channel.topic][sec * 1_000_000_000 + nsec] = bytes(msg.data)
    return out

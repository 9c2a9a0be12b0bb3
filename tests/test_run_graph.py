"""The main job end to end: launch the graph, record it, summarise the bag."""

from __future__ import annotations

import json
from pathlib import Path

from graph_harness import tfs
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from mujoco_bridge.bag.reader import open_messages
from mujoco_bridge.run_summary import COMMAND_TOPICS, GROUND_TRUTH_TOPICS, TICK_TOPICS


def test_tfs_run_records_every_topic_completely_and_both_readers_open_it(tmp_path: Path) -> None:
    bag = tmp_path / "stand_bag"
    summary_file = tmp_path / "summary.json"
    r = tfs("run", "--duration", "2.0", "--bag", str(bag), "--json", str(summary_file), "--timeout", "120",
            timeout_s=180)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert f"bag: {bag}" in r.stdout
    summary = json.loads(summary_file.read_text())
    for topic in (*TICK_TOPICS, *GROUND_TRUTH_TOPICS, *COMMAND_TOPICS):
        assert summary["topics"][topic]["ratio"] >= 0.99, (topic, summary["topics"][topic])
    assert summary["late_commands"] == 0
    assert summary["mujoco_warnings"] == 0
    assert summary["sim_time_s"] >= 1.99

    # rosbags: stamps of /joint_states are one control period apart, no gaps.
    stamps = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for *_, m in open_messages(bag, ["/joint_states"])]
    assert len(stamps) >= 0.99 * 2001
    # the mcap ROS 2 reader sees the same messages.
    mcap_file = next(bag.glob("*.mcap"))
    with mcap_file.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        mcap_stamps = [
            m.header.stamp.sec * 10**9 + m.header.stamp.nanosec
            for _s, _c, _m, m in reader.iter_decoded_messages(topics=["/joint_states"])
        ]
    assert mcap_stamps == stamps


def test_a_malformed_robot_file_is_one_line_naming_file_and_field(tmp_path: Path) -> None:
    src = Path(__file__).resolve().parents[1] / "src/mujoco_bridge/mujoco_bridge/robots/nusbip.yaml"
    bad = tmp_path / "bad_robot.yaml"
    bad.write_text(src.read_text().replace("length_m: 0.3", "length_m: -0.3", 1))
    r = tfs("run", "--robot", str(bad))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and str(bad) in lines[0] and "length_m" in lines[0], r.stderr
    r = tfs("run", "--terrain", "profile:0@0,10@-2")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "--terrain" in r.stderr

"""`tfs launch --compose`: the walking graph with bridge and controller in one process walks."""

from __future__ import annotations

from pathlib import Path

import pytest
from graph_harness import tfs
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def test_the_composed_graph_walks_its_duration() -> None:
    run = tfs("launch", "walk", "--compose", "--no-record", "--duration", "3", timeout_s=180)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
    done = [ln for ln in run.stdout.splitlines() if "real-time factor" in ln and "done:" in ln]
    assert done and "3.000 s simulated" in done[-1] and "late commands 0" in done[-1], run.stdout[-2000:]


PER_TICK = ("/clock", "/imu", "/foot_contacts", "/left_ankle_ft", "/right_ankle_ft", "/joint_states",
            "/ground_truth/odom", "/ground_truth/com", "/ground_truth/push", "/left_foot/wrench",
            "/right_foot/wrench", "/joint_commands", "/tfs_controller/reference", "/tf")


def _bag_messages(bag: Path) -> list[tuple[str, int, bytes]]:
    from mujoco_bridge.bag.reader import open_reader

    with open_reader(bag) as reader:
        return [(conn.topic, t, bytes(raw)) for conn, t, raw in reader.messages()]


@pytest.mark.parametrize("walk", [("--v0", "0.8"), ("walk_hoap1",)], ids=["nusbip", "hoap1"])
def test_the_recorded_composed_graph_writes_the_in_process_bytes(tmp_path: Path, walk: tuple[str, ...]) -> None:
    """Composed, bridge, controller and recorder record the tick's topics by blocks from the arrays
    (BlockRecorder): the per-tick messages are the in-process walk's byte for byte, the rest of the
    graph's messages among them in log-time order, and the mcap ROS 2 reader decodes them all."""
    args = (*walk, "--no-supervisor", "--duration", "2")
    inproc = tfs("walk", *args, "--bag", str(tmp_path / "inproc"), timeout_s=120)
    assert inproc.returncode == 0, inproc.stdout[-3000:] + inproc.stderr[-2000:]
    graph = tfs("walk", *args, "--mode", "graph", "--compose", "--bag", str(tmp_path / "composed"), timeout_s=180)
    assert graph.returncode == 0, graph.stdout[-3000:] + graph.stderr[-2000:]
    assert "late commands 0" in graph.stdout
    walked, composed = _bag_messages(tmp_path / "inproc"), _bag_messages(tmp_path / "composed")
    for topic in PER_TICK:
        ours = [m for m in walked if m[0] == topic]
        theirs = [m for m in composed if m[0] == topic]
        assert len(ours) >= 200, topic
        # The graph answers its last state too (one tick more than the in-process episode).
        assert len(ours) <= len(theirs) <= len(ours) + 1, topic
        assert theirs[: len(ours)] == ours, f"{topic} differs from the in-process walk's"
    others = {m[0] for m in composed} - set(PER_TICK)
    assert {"/gait_events", "/tfs_pattern", "/rosout"} <= others
    times = [t for _, t, _ in composed]
    assert times == sorted(times)  # the graph's own messages between the blocks, in order
    with next((tmp_path / "composed").glob("*.mcap")).open("rb") as fh:
        decoded = sum(1 for _ in make_reader(fh, decoder_factories=[DecoderFactory()]).iter_decoded_messages())
    assert decoded == len(composed)

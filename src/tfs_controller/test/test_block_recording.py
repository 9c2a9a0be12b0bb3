"""The in-process bag written by blocks of ticks (BlockRecorder, the default) against the
per-tick path on the same episode: the same messages, in the same order, decoded by both
readers, and the same summary (issue #15: bags of the new path are byte-compatible)."""

from __future__ import annotations

from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from mujoco_bridge.bag.reader import open_reader
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.run_summary import summarize
from tfs_controller.episode import Episode
from tfs_pattern_gen.core.pattern_file import load_pattern


def _record(bag: Path, block_ticks: int, robot_name: str, pattern: str, v0: float, seconds: float,
            stand_between: tuple[int, int] | None = None) -> None:
    pf = load_pattern(pattern)
    ticks = [0]

    def hook(_sim: object, _sensed: object, ctrl: object) -> None:
        # Stand for a while: the controller then has no reference, a tick of another layout.
        if stand_between is not None:
            if ticks[0] == stand_between[0]:
                ctrl.stand()  # type: ignore[attr-defined]
            elif ticks[0] == stand_between[1]:
                ctrl.walk()  # type: ignore[attr-defined]
        ticks[0] += 1

    ep = Episode(load_robot(robot_name), parse_terrain("flat"), pf.pattern, v0, seconds, bag_dir=bag,
                 frontal=pf.frontal, tick_hook=hook, stop_on_fall=False, record_block_ticks=block_ticks)
    while ep.tick():
        pass
    ep.close()


def _messages(bag: Path) -> list[tuple[str, int, bytes]]:
    with open_reader(bag) as reader:
        return [(conn.topic, t, bytes(raw)) for conn, t, raw in reader.messages()]


@pytest.mark.parametrize(("robot", "pattern", "v0", "block", "stand"), [
    ("nusbip", "x_sym", 0.8, 100, None),
    ("nusbip", "x_sym", 0.8, 7, (130, 215)),  # blocks that do not divide the tf period; a layout change
    ("hoap1", "hoap1_fit", 0.3, 100, None),
])
def test_blocks_write_the_per_tick_bytes(tmp_path: Path, robot: str, pattern: str, v0: float, block: int,
                                         stand: tuple[int, int] | None) -> None:
    _record(tmp_path / "ticks", 0, robot, pattern, v0, 1.2, stand)
    _record(tmp_path / "blocks", block, robot, pattern, v0, 1.2, stand)
    ticks, blocks = _messages(tmp_path / "ticks"), _messages(tmp_path / "blocks")
    assert len(blocks) == len(ticks) > 1200 * 13
    for i, (a, b) in enumerate(zip(ticks, blocks, strict=True)):
        assert a == b, f"message {i}: {a[0]} at {a[1]} differs"
    if stand is not None:
        refs = sum(1 for topic, _, _ in blocks if topic == "/tfs_controller/reference")
        assert refs == 1200 - (stand[1] - stand[0])
    summary_t, summary_b = summarize(tmp_path / "ticks", None), summarize(tmp_path / "blocks", None)
    assert summary_t["topics"] == summary_b["topics"]
    # The mcap library's ROS 2 reader decodes every message of the block bag.
    with next((tmp_path / "blocks").glob("*.mcap")).open("rb") as fh:
        decoded = sum(1 for _ in make_reader(fh, decoder_factories=[DecoderFactory()]).iter_decoded_messages())
    assert decoded == len(blocks)

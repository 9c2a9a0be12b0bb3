"""``BagWriter.write_rows`` (many ticks' records as byte rows) against ``write_batch`` one tick at a
time: the same MCAP file, byte for byte, whatever the payload sizes, block length and inserts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from mujoco_bridge.bag import BagWriter
from mujoco_bridge.bag.reader import open_reader
from mujoco_bridge.bag.rows import RecordRows, cdr_stamps

TOPICS = ("/a", "/b", "/c", "/d")


@st.composite
def blocks(draw: st.DrawFn) -> tuple[list[int], int, int, dict[int, list[tuple[int, bytes]]], int]:
    sizes = draw(st.lists(st.integers(1, 40), min_size=1, max_size=3))
    n = draw(st.integers(1, 30))
    first = draw(st.integers(0, 10**9))
    rows = draw(st.sets(st.integers(0, n - 1), max_size=4))
    inserts = {r: [(3, bytes(draw(st.binary(min_size=0, max_size=20))))] for r in sorted(rows)}
    before = draw(st.integers(0, len(sizes)))
    return sizes, n, first, inserts, before


def _writer(path: Path) -> BagWriter:
    w = BagWriter(path)
    for t in TOPICS:
        w.add_topic(t, "std_msgs/msg/String")
    return w


@settings(max_examples=8, deadline=None)
@given(blocks())
def test_rows_write_the_bytes_of_one_batch_per_tick(tmp_path_factory, case) -> None:  # type: ignore[no-untyped-def]
    sizes, n, first, inserts, before = case
    tmp = tmp_path_factory.mktemp("rows")
    rng = np.random.default_rng(len(sizes) * 1000 + n)
    payloads = [rng.integers(0, 256, (n, s), dtype=np.uint8) for s in sizes]
    stamps = first + 1000 * np.arange(n, dtype=np.int64)  # within one flush period

    per_tick = _writer(tmp / "ticks" / "bag")  # one name: metadata holds the file name
    for r in range(n):
        items = [(k, payloads[k][r].tobytes()) for k in range(len(sizes))]
        per_tick.write_batch(int(stamps[r]), items[:before] + inserts.get(r, []) + items[before:])
    per_tick.close()

    by_rows = _writer(tmp / "rows" / "bag")
    rows = RecordRows([by_rows.cid(k) for k in range(len(sizes))], [p[0].tobytes() for p in payloads], n + 3)
    for k, p in enumerate(payloads):
        rows.payload(k)[:n] = p
    rows.set_times(stamps)
    by_rows.write_rows(rows, stamps, inserts, insert_before=before)
    by_rows.close()

    assert (tmp / "rows" / "bag" / "bag.mcap").read_bytes() == (tmp / "ticks" / "bag" / "bag.mcap").read_bytes()
    with open_reader(tmp / "rows" / "bag") as reader:
        assert sum(1 for _ in reader.messages()) == n * len(sizes) + len(inserts)


def test_stamp_and_float_columns_are_cdr() -> None:
    stamps = np.array([0, 1_500_000_001, 7 * 10**9 + 9], np.int64)
    assert cdr_stamps(stamps)[1].tobytes() == (1).to_bytes(4, "little") + (500_000_001).to_bytes(4, "little")
    rows = RecordRows([1, 2], [bytes(4 + 8 + 16), bytes(3)], 3)  # payloads not 8-aligned in the row
    rows.payload_floats(0, 12, 2)[:] = np.arange(6.0).reshape(3, 2)
    rows.payload_stamp(0, 4)[:] = cdr_stamps(stamps)
    payload = rows.payload(0)[2].tobytes()
    assert payload[12:] == np.array([4.0, 5.0], "<f8").tobytes()
    assert payload[4:12] == (7).to_bytes(4, "little") + (9).to_bytes(4, "little")
    rows.set_times(stamps[:2])
    times = rows.array[1, rows.starts[1] + 15 : rows.starts[1] + 31].tobytes()  # log, then publish time
    assert times == (1_500_000_001).to_bytes(8, "little") * 2

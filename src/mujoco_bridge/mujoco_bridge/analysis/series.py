"""Loading a bag into numpy arrays, one record of arrays per topic.

Deserializing every message with rosbags costs ~70 us for a JointState, far
too slow for a 60 s bag at 1 kHz (~700k messages). The bridge's messages have
a fixed layout per topic (same frame ids, same joint names, same array
lengths), so each topic's raw CDR payloads are stacked into one (N, L) byte
matrix and the float fields are read as strided numpy views. The layout is
found by walking the first payload; a topic whose payloads differ in length
or structure falls back to walking each payload (slower, still correct).
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.bag.reader import BagError, open_reader

if TYPE_CHECKING:
    from typing_extensions import Buffer

# Field layouts (ROS 2 message definitions flattened). Tokens:
#   ("time", name)   builtin_interfaces/Time (int32 sec, uint32 nanosec)
#   ("header", name) std_msgs/Header: Time stamp + string frame_id
#   ("str", None)    a string whose value is not needed
#   ("strs", name)   string[]
#   ("f64", name, n) float64[n] (fixed: points, quaternions, covariances)
#   ("f64s", name)   float64[] (variable)
_HEADER: list[tuple[Any, ...]] = [("header", "stamp")]
LAYOUTS: dict[str, list[tuple[Any, ...]]] = {
    "rosgraph_msgs/msg/Clock": [("time", "stamp")],
    "sensor_msgs/msg/JointState": [*_HEADER, ("strs", "name"), ("f64s", "position"), ("f64s", "velocity"),
                                   ("f64s", "effort")],
    "geometry_msgs/msg/WrenchStamped": [*_HEADER, ("f64", "force", 3), ("f64", "torque", 3)],
    "geometry_msgs/msg/PointStamped": [*_HEADER, ("f64", "point", 3)],
    "nav_msgs/msg/Odometry": [*_HEADER, ("str", None), ("f64", "position", 3), ("f64", "orientation", 4),
                              ("f64", "pose_covariance", 36), ("f64", "linear", 3), ("f64", "angular", 3),
                              ("f64", "twist_covariance", 36)],
    "sensor_msgs/msg/Imu": [*_HEADER, ("f64", "orientation", 4), ("f64", "orientation_covariance", 9),
                            ("f64", "angular_velocity", 3), ("f64", "angular_velocity_covariance", 9),
                            ("f64", "linear_acceleration", 3), ("f64", "linear_acceleration_covariance", 9)],
}
_SKIP = {"pose_covariance", "twist_covariance", "orientation_covariance", "angular_velocity_covariance",
         "linear_acceleration_covariance"}


@dataclass
class TopicSeries:
    """One topic as arrays: ``t`` (s, header stamp or log time), ``fields`` name -> (N, k) float64."""

    topic: str
    msgtype: str
    t: NDArray[np.float64]
    fields: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    names: list[str] = field(default_factory=list)  # JointState names (constant over the topic)

    def __len__(self) -> int:
        return int(self.t.size)

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        return self.fields[name]

    def column(self, fld: str, name: str) -> NDArray[np.float64]:
        """One named entry of a JointState array, e.g. ``column("position", "left_knee")``."""
        return self.fields[fld][:, self.names.index(name)]


@dataclass
class _Layout:
    offsets: dict[str, tuple[int, int]]  # field -> (byte offset, float64 count)
    names: dict[str, list[str]]
    stamp: int  # byte offset of the header stamp
    length: int
    structure: NDArray[np.bool_]  # bytes of lengths and strings: equal in payloads of one layout


def _walk(buf: bytes | memoryview, layout: list[tuple[Any, ...]]) -> _Layout:
    """Offsets of every field in one little-endian CDR payload."""
    if len(buf) < 4 or buf[1] != 1:  # encapsulation: CDR_LE only (what ROS 2 RMWs write)
        raise ValueError("not a little-endian CDR payload")
    pos = 4
    stamp = 4
    offsets: dict[str, tuple[int, int]] = {}
    names: dict[str, list[str]] = {}
    spans: list[tuple[int, int]] = []  # (start, end) of length prefixes and string bytes

    def align(n: int) -> None:
        nonlocal pos
        pos = 4 + (pos - 4 + n - 1) // n * n  # alignment is relative to the payload after the header

    def u32() -> int:
        nonlocal pos
        align(4)
        (v,) = struct.unpack_from("<I", buf, pos)
        spans.append((pos, pos + 4))
        pos += 4
        return int(v)

    def string() -> str:
        nonlocal pos
        n = u32()
        s = bytes(buf[pos:pos + max(n - 1, 0)]).decode()
        spans.append((pos, pos + n))
        pos += n
        return s

    for tok in layout:
        kind, name = tok[0], tok[1]
        if kind in ("time", "header"):
            align(4)
            stamp = pos
            pos += 8
            if kind == "header":
                string()
        elif kind == "str":
            string()
        elif kind == "strs":
            names[name] = [string() for _ in range(u32())]
        elif kind in ("f64", "f64s"):
            count = tok[2] if kind == "f64" else u32()
            if count:  # no padding before an empty array
                align(8)
            offsets[name] = (pos, count)
            pos += 8 * count
        if pos > len(buf):
            raise ValueError("payload shorter than its layout")
    # Padding bytes are left uninitialised by the serializer, so only these are compared.
    mask = np.zeros(len(buf), dtype=bool)  # covers any slack after the last field too
    for a, b in spans:
        mask[a:b] = True
    return _Layout(offsets, names, stamp, pos, mask)


def payload_layout(buf: bytes | memoryview, msgtype: str) -> _Layout:
    """Field offsets, stamp offset and exact length of one CDR payload of a known type."""
    return _walk(buf, LAYOUTS[msgtype])


def _stamp_s(mat: NDArray[np.uint8], off: int) -> NDArray[np.float64]:
    sec = mat[:, off:off + 4].copy().view("<i4")[:, 0].astype(np.float64)
    nsec = mat[:, off + 4:off + 8].copy().view("<u4")[:, 0].astype(np.float64)
    return sec + 1e-9 * nsec


def _decode_uniform(mat: NDArray[np.uint8], layout: _Layout) -> tuple[NDArray[np.float64],
                                                                      dict[str, NDArray[np.float64]]]:
    """All payloads (rows of ``mat``) share ``layout``: read each field as a column block."""
    out: dict[str, NDArray[np.float64]] = {}
    t = _stamp_s(mat, layout.stamp)
    for name, (off, count) in layout.offsets.items():
        if name in _SKIP:
            continue
        out[name] = np.ascontiguousarray(mat[:, off:off + 8 * count]).view("<f8").reshape(len(mat), count)
    return t, out


def _decode_each(raws: list[bytes], spec: list[tuple[Any, ...]]) -> tuple[NDArray[np.float64],
                                                                           dict[str, NDArray[np.float64]]]:
    """Fallback: walk every payload (array lengths may vary; short rows are padded with NaN)."""
    t = np.empty(len(raws))
    cols: dict[str, list[NDArray[np.float64]]] = {}
    for i, raw in enumerate(raws):
        lay = _walk(raw, spec)
        sec, nsec = struct.unpack_from("<iI", raw, lay.stamp)
        t[i] = sec + 1e-9 * nsec
        for name, (off, count) in lay.offsets.items():
            if name not in _SKIP:
                cols.setdefault(name, []).append(np.frombuffer(raw, "<f8", count, off))
    out = {}
    for name, rows in cols.items():
        width = max(r.size for r in rows)
        arr = np.full((len(rows), width), np.nan)
        for i, r in enumerate(rows):
            arr[i, :r.size] = r
        out[name] = arr
    return t, out


def decode_topic(topic: str, msgtype: str, raws: list[bytes] | NDArray[np.uint8],
                 log_t: NDArray[np.float64]) -> TopicSeries:
    """Decode one topic's payloads: a list of bytes, or an (N, L) byte matrix of equal-length ones.

    A type without a known layout keeps only its log times.
    """
    spec = LAYOUTS.get(msgtype)
    if spec is None or len(raws) == 0:
        return TopicSeries(topic, msgtype, log_t)
    first = _walk(bytes(raws[0]), spec)
    names = next(iter(first.names.values()), [])
    # rclpy's serializer may leave a few bytes of slack after the last field: compare payload lengths.
    if isinstance(raws, np.ndarray):
        mat = raws
    elif all(len(r) == len(raws[0]) for r in raws):
        mat = np.frombuffer(b"".join(raws), dtype=np.uint8).reshape(len(raws), len(raws[0]))
    else:
        mat = None
    if mat is not None and not (mat[:, first.structure] == mat[0, first.structure]).all():
        mat = None  # same length, other names or frame ids
    if mat is not None:
        t, fields = _decode_uniform(mat, first)
    else:
        rows = [bytes(r) for r in raws] if isinstance(raws, np.ndarray) else raws
        t, fields = _decode_each(rows, spec)
    if msgtype != "rosgraph_msgs/msg/Clock" and not np.any(t):
        t = log_t  # unstamped publisher: the recorder's receipt time is all there is
    return TopicSeries(topic, msgtype, t, fields, names)


_MCAP_MAGIC = b"\x89MCAP0\r\n"
_MSG_HEADER = 1 + 8 + 2 + 4 + 8 + 8  # opcode, record length, channel id, sequence, log time, publish time


def _mcap_raw(mcap: Path, topics: set[str]) -> dict[str, tuple[NDArray[np.uint8] | list[bytes], NDArray[np.int64]]]:
    """Payloads per topic straight from an uncompressed MCAP file, via its chunk and message indexes.

    No per-message Python: each chunk's message index gives the offsets of one
    channel's records, and equal-length payloads are gathered as one byte
    matrix. Raises ValueError for anything this path does not handle
    (compression, no summary); the caller then iterates with rosbags.
    """
    from mcap.reader import make_reader

    with mcap.open("rb") as f:
        summary = make_reader(f).get_summary()
    if summary is None or not summary.chunk_indexes:
        raise ValueError("no MCAP summary")
    chan = {cid: c.topic for cid, c in summary.channels.items() if c.topic in topics}
    buf = np.memmap(mcap, dtype=np.uint8, mode="r")
    if bytes(buf[:8]) != _MCAP_MAGIC:
        raise ValueError("not an MCAP file")
    parts: dict[str, list[tuple[NDArray[np.int64], NDArray[np.int64]]]] = {t: [] for t in chan.values()}
    for ci in summary.chunk_indexes:
        if ci.compression:
            raise ValueError(f"compressed chunks ({ci.compression})")
        # chunk record: opcode, length, start/end time, size, crc, compression string, records length
        records = ci.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + 8
        for cid, off in ci.message_index_offsets.items():
            if cid not in chan:
                continue
            (n_bytes,) = struct.unpack_from("<I", cast("Buffer", buf), off + 9 + 2)  # numpy stubs lack __buffer__
            entries = np.frombuffer(buf, dtype="<u8", count=n_bytes // 8, offset=off + 15).reshape(-1, 2)
            parts[chan[cid]].append((entries[:, 0].astype(np.int64), records + entries[:, 1].astype(np.int64)))
    out: dict[str, tuple[NDArray[np.uint8] | list[bytes], NDArray[np.int64]]] = {}
    for topic, chunks in parts.items():
        if not chunks:
            continue
        log_t = np.concatenate([c[0] for c in chunks])
        at = np.concatenate([c[1] for c in chunks])
        order = np.argsort(log_t, kind="stable")
        log_t, at = log_t[order], at[order]
        lengths = buf[(at + 1)[:, None] + np.arange(8)].copy().view("<u8")[:, 0].astype(np.int64) - (_MSG_HEADER - 9)
        start = at + _MSG_HEADER
        if (lengths == lengths[0]).all():
            mats = []
            for lo in range(0, at.size, 4096):  # blocks keep the gather index small
                s0 = start[lo:lo + 4096]
                mats.append(buf[s0[:, None] + np.arange(int(lengths[0]))])
            out[topic] = (np.concatenate(mats), log_t)
        else:
            out[topic] = ([bytes(buf[a:a + n]) for a, n in zip(start, lengths, strict=True)], log_t)
    return out


@dataclass
class BagSeries:
    """A bag as arrays: ``topics`` name -> TopicSeries; ``types`` name -> msgtype of every topic."""

    path: Path
    topics: dict[str, TopicSeries]
    types: dict[str, str]
    counts: dict[str, int]
    start_s: float
    end_s: float

    def get(self, topic: str) -> TopicSeries | None:
        ts = self.topics.get(topic)
        return ts if ts is not None and len(ts) else None

    def require(self, topic: str) -> TopicSeries:
        ts = self.get(topic)
        if ts is None:
            raise BagError(self.path, f"no {topic} messages in the bag (not a bridge run?)")
        return ts


def load_bag(bag: Path | str, topics: Iterable[str] | Callable[[str, str], bool] | None = None) -> BagSeries:
    """Read the wanted topics as arrays; BagError when unreadable.

    ``topics``: names, a predicate on (topic, msgtype), or None for every topic with a known layout.
    """
    wanted: Callable[[str, str], bool]
    if topics is None:
        def wanted(topic: str, msgtype: str) -> bool:
            return msgtype in LAYOUTS
    elif callable(topics):
        wanted = topics
    else:
        names = set(topics)

        def wanted(topic: str, msgtype: str) -> bool:
            return topic in names
    raws: dict[str, list[bytes]] = {}
    logs: dict[str, list[int]] = {}
    with open_reader(bag) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        counts = {name: info.msgcount for name, info in reader.topics.items()}
        conns = [c for c in reader.connections if wanted(c.topic, c.msgtype)]
        start, end = reader.start_time, reader.end_time
        path = Path(cast(Path, reader.paths[0]))  # open_reader passes a pathlib.Path
        mcaps = sorted(path.glob("*.mcap"))
        fast: dict[str, tuple[Any, NDArray[np.int64]]] | None = None
        if len(mcaps) == 1:
            try:
                fast = _mcap_raw(mcaps[0], {c.topic for c in conns})
            except (ValueError, OSError, struct.error, IndexError):
                fast = None  # an MCAP this path does not read: let rosbags iterate
        if fast is None:
            try:
                for conn, stamp, raw in reader.messages(connections=conns):
                    raws.setdefault(conn.topic, []).append(raw)
                    logs.setdefault(conn.topic, []).append(stamp)
            except Exception as err:  # rosbags raises assorted errors on torn chunks
                raise BagError(path, f"unreadable messages ({type(err).__name__}: {err})") from None
            fast = {t: (raws[t], np.asarray(logs[t], dtype=np.int64)) for t in raws}
    series = {}
    try:
        for topic, (payloads, log_ns) in fast.items():
            series[topic] = decode_topic(topic, types[topic], payloads, log_ns.astype(np.float64) * 1e-9)
    except (ValueError, struct.error) as err:
        raise BagError(path, f"cannot decode {topic} ({types[topic]}): {err}") from None
    if not counts or sum(counts.values()) == 0:
        raise BagError(path, "empty bag: it holds no messages")
    return BagSeries(path, series, types, counts, start * 1e-9 if start < 2**62 else 0.0,
                     end * 1e-9 if end > 0 else 0.0)

"""Crash-safe rosbag2 (MCAP, cdr) writer on top of ``rosbags.rosbag2.Writer``."""

from __future__ import annotations

import ast
import struct
import textwrap
from collections import defaultdict
from collections.abc import Mapping, Sequence
from functools import lru_cache
from io import BytesIO, StringIO
from pathlib import Path
from types import MethodType, TracebackType
from typing import Any, Literal, Self

import numpy as np
from numpy.typing import NDArray
from rosbags.interfaces import Connection, ConnectionExtRosbag2, MessageDefinition, MessageDefinitionFormat
from rosbags.rosbag2 import CompressionMode, StoragePlugin, Writer, WriterError
from rosbags.rosbag2.metadata import dump_qos_v9, parse_qos
from rosbags.rosbag2.storage_mcap import PendingChunk
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.store import Typestore
from ruamel.yaml import YAML

from mujoco_bridge.bag.rows import MESSAGE_FIXED as _MESSAGE_FIXED
from mujoco_bridge.bag.rows import MESSAGE_HEAD as _MESSAGE_HEAD
from mujoco_bridge.bag.rows import RecordRows

#: Metadata format version rosbag2 writes on Jazzy (offered_qos_profiles as a list).
ROSBAG2_VERSION: Literal[9] = 9


def qos_yaml(profiles: Sequence[Mapping[str, Any]]) -> str:
    """Dump offered QoS profiles (rosbag2 v9 dicts: ``history: keep_last`` ...) as a YAML string."""
    if not profiles:
        return ""
    return _qos_yaml(repr([list(dict(p).items()) for p in profiles]))  # plain values: repr round-trips


def _safe_dump(data: Any) -> str:
    """``data`` as rosbags writes its YAML (ruamel, safe, block style)."""
    stream = StringIO()
    yaml = YAML(typ="safe")
    yaml.default_flow_style = False
    yaml.dump(data, stream)
    return stream.getvalue()


@lru_cache(maxsize=64)
def _qos_yaml(key: str) -> str:
    """Once per distinct profile list (a bag's topics share a few): a YAML dump costs milliseconds."""
    return _safe_dump([dict(p) for p in ast.literal_eval(key)]).strip()


@lru_cache(maxsize=64)
def _parse_qos(text: str) -> tuple[Any, ...]:
    return tuple(parse_qos(text)) if text else ()


@lru_cache(maxsize=64)
def _channel_qos(text: str) -> str:
    """What rosbags' ``add_connection`` stores as a channel's ``offered_qos_profiles`` for the
    profiles ``text`` parses to (its v9 dump through ruamel, the same call), once per text."""
    return _safe_dump(dump_qos_v9(list(_parse_qos(text)))).strip()


def _add_connection(writer: Writer, topic: str, msgtype: str, msgdef: str, rihs01: str, qos_text: str) -> Connection:
    """rosbags 0.11.9's ``Writer.add_connection`` (cdr), the same records, with the channel's QoS
    text made once per distinct profile list: it dumped the QoS through ruamel for every topic of
    every bag."""
    assert writer.storage is not None
    fmt = MessageDefinitionFormat.IDL if msgdef.startswith("=" * 80 + "\nIDL: ") else MessageDefinitionFormat.MSG
    connection = Connection(
        id=len(writer.connections) + 1, topic=topic, msgtype=msgtype, msgdef=MessageDefinition(fmt, msgdef),
        digest=rihs01, msgcount=0,
        ext=ConnectionExtRosbag2(serialization_format="cdr", offered_qos_profiles=list(_parse_qos(qos_text))),
        owner=writer,
    )
    for conn in writer.connections:
        if conn.topic == connection.topic and conn.msgtype == connection.msgtype and conn.ext == connection.ext:
            raise WriterError(f"Connection can only be added once: {connection!r}.")
    if msgtype not in writer.added_types:
        writer.storage.add_msgtype(connection)
        writer.added_types.add(msgtype)
    writer.storage.add_connection(connection, _channel_qos(qos_text))
    writer.connections.append(connection)
    writer.counts[connection.id] = 0
    return connection


def _bag_information(writer: Writer) -> dict[str, Any]:
    """rosbags 0.11.9's ``Writer.close`` metadata (no compression: this writer never sets any)."""
    assert writer.storage is not None
    dst = writer.storage.path  # type: ignore[attr-defined]
    duration = max(0, writer.max_timestamp - writer.min_timestamp)
    start = writer.min_timestamp
    count = sum(writer.counts.values())
    return {
        "version": writer.version,
        "storage_identifier": writer.storage_plugin.name.lower(),
        "relative_file_paths": [dst.name],
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": count,
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": x.topic,
                    "type": x.msgtype,
                    "serialization_format": x.ext.serialization_format,
                    "offered_qos_profiles": dump_qos_v9(x.ext.offered_qos_profiles),
                    "type_description_hash": x.digest,
                },
                "message_count": writer.counts[x.id],
            }
            for x in writer.connections
            if isinstance(x.ext, ConnectionExtRosbag2)
        ],
        "compression_format": "",
        "compression_mode": "",
        "files": [
            {
                "path": dst.name,
                "starting_time": {"nanoseconds_since_epoch": start},
                "duration": {"nanoseconds": duration},
                "message_count": count,
            },
        ],
        "custom_data": writer.custom_data or None,
        "ros_distro": "rosbags",
    }


FOLD_SAFE_WIDTH = 76  # ruamel's best width (80) minus the outer document's indent, and a margin


def _one_dump_is_exact(inner: str) -> bool:
    """Whether ``inner`` indented by two is what ruamel writes for it one level down: a line
    could fold differently there only if it is long and has a space inside its value."""
    return all(len(line) <= FOLD_SAFE_WIDTH or " " not in line.lstrip(" -").partition(": ")[2]
               for line in inner.splitlines())


def _close_writer(writer: Writer) -> None:
    """rosbags 0.11.9's ``Writer.close``, the same files, with the metadata dumped through ruamel
    once instead of twice (metadata.yaml is the MCAP file's copy one level down; 15 ms a bag).
    Falls back to rosbags' own close when a long value with a space could fold differently."""
    if writer.compression_mode != CompressionMode.NONE or writer.version != ROSBAG2_VERSION:
        writer.close()
        return
    inner = _safe_dump(_bag_information(writer))
    if not _one_dump_is_exact(inner):
        writer.close()
        return
    metadata_text = "rosbag2_bagfile_information:\n" + textwrap.indent(inner, "  ")
    storage, writer.storage = writer.storage, None
    assert storage is not None
    storage.close(writer.version, inner.strip())
    tmp = writer.metapath.with_suffix(".yaml.tmp")
    tmp.write_text(metadata_text, "utf8")
    tmp.replace(writer.metapath)


def _close_chunk(storage: Any) -> None:
    """rosbags 0.11.9's ``McapWriter.close_chunk`` with the same bytes, but each channel's
    message index packed in one call: rosbags writes two ``int.to_bytes`` per message there,
    which was a seventh of an in-process tick's recording. Installed on the writer instance
    by ``BagWriter`` (rosbags' own ``write`` and ``close`` call it too)."""
    chunk = storage.chunk
    data = chunk.bio.getvalue()
    compressed = storage.compressor(data)
    compression = storage.compression.encode()
    tail = struct.pack("<I", len(compression)) + compression + struct.pack("<Q", len(compressed))
    rec = struct.pack("<QQQI", chunk.message_start_time, chunk.message_end_time, len(data), 0) + tail
    bio = storage.bio
    chunk_start = bio.tell()
    bio.write(struct.pack("<BQ", 0x06, len(rec) + len(compressed)))
    bio.write(rec)
    bio.write(compressed)
    chunk_end = bio.tell()
    offsets: list[tuple[int, int]] = []
    row_index = getattr(storage, "row_index", {})  # BagWriter.write_rows' entries, as arrays
    for cid, msgs in chunk.msgs.items():
        offsets.append((cid, bio.tell()))
        pairs = np.array(msgs, dtype="<u8").reshape(-1, 2)  # (log time, offset) pairs
        if row_index.get(cid):
            pairs = np.concatenate([pairs, *row_index[cid]])
            if msgs:  # both kinds: back to the order written, which is the offsets' order
                pairs = pairs[np.argsort(pairs[:, 1], kind="stable")]
        index = pairs.tobytes()
        bio.write(struct.pack("<BQHI", 0x07, 2 + 4 + len(index), cid, len(index)))
        bio.write(index)
    info = BytesIO()
    info.write(struct.pack("<QQQQI", chunk.message_start_time, chunk.message_end_time, chunk_start,
                           chunk_end - chunk_start, len(offsets) * 10))
    for cid, offset in offsets:
        info.write(struct.pack("<HQ", cid, offset))
    info.write(struct.pack("<Q", bio.tell() - chunk_end))
    info.write(tail + struct.pack("<Q", len(data)))
    storage.chunks.append(info)
    storage.chunk = PendingChunk(2**63 - 1, 0, BytesIO(), defaultdict(list))
    storage.row_index = defaultdict(list)


class BagWriter:
    """rosbag2 directory writer (one ``.mcap``, serialization cdr, ros2msg schemas).

    Crash safety: whenever the newest log time is ``flush_period_ns`` past the last
    flush, the pending MCAP chunk is closed and the file flushed to the OS, so a
    SIGKILL loses at most ``flush_period_ns`` of recorded time. The killed bag has no
    ``metadata.yaml`` and no MCAP summary; ``recover_bag`` rebuilds it.
    """

    def __init__(self, bag_dir: Path, flush_period_ns: int = 500_000_000) -> None:
        """Create ``bag_dir`` (must not exist) and open the MCAP file."""
        if flush_period_ns <= 0:
            raise ValueError(f"flush_period_ns must be > 0, got {flush_period_ns}")
        self.bag_dir = Path(bag_dir)
        self.flush_period_ns = int(flush_period_ns)
        self._typestore = get_typestore(Stores.ROS2_JAZZY)
        self._writer = Writer(self.bag_dir, version=ROSBAG2_VERSION, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        storage = self._writer.storage
        storage.close_chunk = MethodType(_close_chunk, storage)  # type: ignore[union-attr]
        storage.row_index = defaultdict(list)  # type: ignore[union-attr]
        self._connections: list[Connection] = []
        self._cids: list[int] = []  # each handle's MCAP channel id
        self._last_flush_ns: int | None = None
        self._closed = False

    @property
    def typestore(self) -> Typestore:
        """The ROS2_JAZZY typestore used for schemas and ``write_msg``."""
        return self._typestore

    @property
    def mcap_path(self) -> Path:
        """Path of the MCAP file being written."""
        return self.bag_dir / f"{self.bag_dir.name}.mcap"

    def add_topic(
        self,
        topic: str,
        msgtype: str,
        offered_qos_profiles: str | None = None,
        *,
        msgdef: str | None = None,
        rihs01: str | None = None,
    ) -> int:
        """Register a topic; returns the handle for ``write_raw``/``write_msg``.

        ``offered_qos_profiles`` is a YAML list of QoS dicts (as rosbag2 stores it).
        ``msgdef``/``rihs01`` bypass the typestore (used by recovery for unknown types).
        """
        qos_text = offered_qos_profiles or ""
        if msgdef is None or rihs01 is None:
            if msgtype not in self._typestore.fielddefs:
                raise ValueError(f"{topic}: message type {msgtype!r} is unknown to the ROS2_JAZZY typestore")
            msgdef = self._typestore.generate_msgdef(msgtype, ros_version=2)[0]
            rihs01 = self._typestore.hash_rihs01(msgtype)
        if self._writer.storage is None:
            raise ValueError("the bag is closed")
        conn = _add_connection(self._writer, topic, msgtype, msgdef, rihs01, qos_text)
        self._connections.append(conn)
        self._cids.append(conn.id)
        return len(self._connections) - 1

    def write_raw(self, handle: int, timestamp_ns: int, cdr: bytes | memoryview) -> None:
        """Write an already CDR-serialized message (e.g. from an rclpy ``raw=True`` subscription)."""
        self.write_batch(timestamp_ns, ((handle, cdr),))

    def write_batch(self, timestamp_ns: int, items: Sequence[tuple[int, bytes | memoryview]]) -> None:
        """Several already serialized messages with one log time: the records ``write_raw`` writes,
        appended to rosbags' pending chunk in one pass (its per-message path costs ~15 us,
        most of it a linear search of the connection list)."""
        storage = self._writer.storage
        if storage is None:
            raise ValueError("the bag is closed")
        ts = int(timestamp_ns)
        chunk = storage.chunk  # type: ignore[attr-defined]
        bio = chunk.bio
        counts = self._writer.counts
        offset = bio.tell()
        parts: list[bytes | memoryview] = []
        stats = storage.channel_stats  # type: ignore[attr-defined]
        for handle, data in items:
            cid = self._cids[handle]
            chunk.msgs[cid].append((ts, offset))
            head = _MESSAGE_HEAD.pack(0x05, _MESSAGE_FIXED + len(data), cid, 0, ts, ts)
            parts.append(head)
            parts.append(data)
            offset += len(head) + len(data)
            stats[cid] += 1
            counts[cid] += 1
        bio.write(b"".join(parts))  # one write per tick
        w = self._writer
        w.min_timestamp = min(ts, w.min_timestamp)  # metadata.yaml's start and duration
        w.max_timestamp = max(ts, w.max_timestamp)
        storage.message_start_time = min(ts, storage.message_start_time)  # type: ignore[attr-defined]
        storage.message_end_time = max(ts, storage.message_end_time)  # type: ignore[attr-defined]
        chunk.message_start_time = min(ts, chunk.message_start_time)
        chunk.message_end_time = max(ts, chunk.message_end_time)
        if bio.tell() > 2**20:  # rosbags' own chunk size
            storage.close_chunk()  # type: ignore[attr-defined]
        self._maybe_flush(ts)

    def cid(self, handle: int) -> int:
        """The MCAP channel id of a handle (for ``RecordRows``)."""
        return self._cids[handle]

    def write_rows(self, rows: RecordRows, stamps_ns: NDArray[np.int64],
                   inserts: Mapping[int, Sequence[tuple[int, bytes]]] | None = None, insert_before: int = 0) -> None:
        """The first ``len(stamps_ns)`` rows of ``rows`` (times already set, stamps increasing),
        as ``write_batch`` would write each row; ``inserts`` {row: messages} puts other
        messages of that row's log time before its record ``insert_before``."""
        storage = self._writer.storage
        if storage is None:
            raise ValueError("the bag is closed")
        n = len(stamps_ns)
        if n == 0:
            return
        inserts = inserts or {}
        chunk = storage.chunk  # type: ignore[attr-defined]
        bio, msgs, row_index = chunk.bio, chunk.msgs, storage.row_index  # type: ignore[attr-defined]
        stats, counts = storage.channel_stats, self._writer.counts  # type: ignore[attr-defined]
        width, starts, cids = rows.width, rows.starts, rows.cids
        split = starts[insert_before] if insert_before < len(starts) else width
        # A channel's index follows the chunk's first message on it (dict order): as write_batch.
        first = [self._cids[h] for h, _ in inserts.get(0, ())]
        for cid in (*cids[:insert_before], *first, *cids[insert_before:]):
            msgs[cid]
        # Each record's offset: its row's start, shifted by what the inserts add before it.
        added = np.zeros(n + 1, np.int64)
        base = bio.tell()
        for r in sorted(inserts):
            added[r + 1] = sum(_MESSAGE_HEAD.size + len(data) for _, data in inserts[r])
        before_row = np.cumsum(added)[:n]
        row_start = base + np.arange(n, dtype=np.int64) * width + before_row
        # Every record's (log time, offset) index entry of the block, one (n, 2) slice per channel.
        pairs = np.empty((len(cids), n, 2), "<u8")
        pairs[:, :, 0] = stamps_ns
        pairs[:, :, 1] = row_start[None, :] + np.array(starts)[:, None]
        if inserts:
            pairs[insert_before:, :, 1] += added[1:].astype("<u8")  # the row's own insert comes first
        for k, cid in enumerate(cids):
            row_index[cid].append(pairs[k])
        stamps = stamps_ns.tolist()
        done = 0
        for r in sorted(inserts):
            if r > done:
                bio.write(rows.array[done:r].data)
            ts, row = stamps[r], rows.array[r]
            bio.write(row[:split].data)
            for handle, data in inserts[r]:
                cid = self._cids[handle]
                msgs[cid].append((ts, bio.tell()))
                bio.write(_MESSAGE_HEAD.pack(0x05, _MESSAGE_FIXED + len(data), cid, 0, ts, ts))
                bio.write(data)
                stats[cid] += 1
                counts[cid] += 1
            bio.write(row[split:].data)
            done = r + 1
        if n > done:
            bio.write(rows.array[done:n].data)
        for cid in cids:
            stats[cid] += n
            counts[cid] += n
        first_ts, last = stamps[0], stamps[-1]
        w = self._writer
        w.min_timestamp = min(first_ts, w.min_timestamp)
        w.max_timestamp = max(last, w.max_timestamp)
        storage.message_start_time = min(first_ts, storage.message_start_time)  # type: ignore[attr-defined]
        storage.message_end_time = max(last, storage.message_end_time)  # type: ignore[attr-defined]
        chunk.message_start_time = min(first_ts, chunk.message_start_time)
        chunk.message_end_time = max(last, chunk.message_end_time)
        if bio.tell() > 2**20:
            storage.close_chunk()  # type: ignore[attr-defined]
        self._maybe_flush(last)

    def write_msg(self, handle: int, timestamp_ns: int, msg: object) -> None:
        """Serialize a rosbags typestore message object and write it."""
        msgtype = self._connections[handle].msgtype
        self.write_raw(handle, timestamp_ns, self._typestore.serialize_cdr(msg, msgtype))

    def _maybe_flush(self, timestamp_ns: int) -> None:
        last = self._last_flush_ns
        if last is None or timestamp_ns < last:
            # First message, or time went backwards (sim reset): restart the period here.
            self._last_flush_ns = timestamp_ns
        elif timestamp_ns - last >= self.flush_period_ns:
            self.flush()
            self._last_flush_ns = timestamp_ns

    def flush(self) -> None:
        """Close the pending MCAP chunk and hand the bytes to the OS.

        This is the one place that uses rosbags internals. Checked against rosbags
        0.11.9 ``rosbag2/storage_mcap.py``: ``McapWriter`` keeps messages (and the
        schema/channel records) in ``self.chunk`` (a ``PendingChunk`` whose ``msgs``
        maps channel id -> index entries) until it exceeds 1 MiB or ``close()``;
        ``close_chunk()`` appends the chunk and its message indexes to ``self.bio``
        (a buffered file) and records the chunk index for the summary. There is no
        public API for this. Not fsync'ed: SIGKILL safety needs only the page cache.
        """
        storage = self._writer.storage
        if storage is None:
            return
        chunk = storage.chunk  # type: ignore[attr-defined]
        if chunk.msgs:  # a chunk without messages would carry bogus start/end times
            storage.close_chunk()  # type: ignore[attr-defined]
        storage.bio.flush()  # type: ignore[attr-defined]

    def close(self) -> None:
        """Write the MCAP summary/footer and ``metadata.yaml`` (idempotent)."""
        if self._closed:
            return
        self._closed = True
        _close_writer(self._writer)

    def abort(self) -> None:
        """Close the file without summary or metadata (as a crash would leave it)."""
        if not self._closed:
            self._closed = True
            self._writer.abort()

    def __enter__(self) -> Self:
        """Context manager: the bag is already open."""
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        """Close the bag, also on error, so what was recorded stays readable."""
        self.close()

"""Recover a rosbag2 MCAP bag whose writer was killed (no metadata.yaml, no summary, torn tail).

The damaged MCAP is scanned record by record from the start; every *complete*
record is kept (schemas, channels, messages, and whole chunks, whose contents are
checked), and the scan stops at the first record that does not fit in the file or
is not a valid MCAP record (the torn tail). A fresh bag is written next to the
original, which is kept renamed ``*.mcap.damaged``: recovery never deletes data.
"""

from __future__ import annotations

import shutil
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from mujoco_bridge.bag.reader import BagError, bag_dir_of, open_reader
from mujoco_bridge.bag.writer import BagWriter

MAGIC = b"\x89MCAP0\r\n"
OP_HEADER, OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK = 0x01, 0x02, 0x03, 0x04, 0x05, 0x06
OP_DATA_END = 0x0F
MAX_OPCODE = 0x10  # opcodes defined by the MCAP spec are 0x01..0x10; anything else is garbage


class _TornError(Exception):
    """A record is cut short or malformed: the damaged region starts here."""


@dataclass
class RecoverResult:
    """What ``recover_bag`` did."""

    bag_dir: Path
    status: str  # "ok" (bag was fine, untouched) or "recovered"
    message_count: int = 0
    topics: dict[str, int] = field(default_factory=dict)
    damaged_files: list[Path] = field(default_factory=list)
    dropped_bytes: int = 0  # bytes after the last complete record (torn tail)
    start_ns: int = 0
    end_ns: int = 0


@dataclass
class _Schema:
    name: str
    encoding: str
    data: str


@dataclass
class _Channel:
    schema_id: int
    topic: str
    encoding: str
    metadata: dict[str, str]


class _Buf:
    """Bounded little-endian cursor over a record body; overruns raise _TornError."""

    def __init__(self, data: memoryview) -> None:
        self.data = data
        self.pos = 0

    def take(self, n: int) -> memoryview:
        if n < 0 or self.pos + n > len(self.data):
            raise _TornError(f"field of {n} bytes overruns its record")
        out = self.data[self.pos : self.pos + n]
        self.pos += n
        return out

    def u16(self) -> int:
        return int(struct.unpack("<H", self.take(2))[0])

    def u32(self) -> int:
        return int(struct.unpack("<I", self.take(4))[0])

    def u64(self) -> int:
        return int(struct.unpack("<Q", self.take(8))[0])

    def string(self) -> str:
        try:
            return str(self.take(self.u32()), "utf-8")
        except UnicodeDecodeError as err:
            raise _TornError("invalid string") from err

    def str_map(self) -> dict[str, str]:
        sub = _Buf(self.take(self.u32()))
        out: dict[str, str] = {}
        while sub.pos < len(sub.data):
            key = sub.string()
            out[key] = sub.string()
        return out


def _records(data: memoryview, start: int) -> Iterator[tuple[int, memoryview, int]]:
    """Yield ``(opcode, body, end_offset)`` for complete records; raise _TornError at the first bad one."""
    pos = start
    while pos < len(data):
        if pos + 9 > len(data):
            raise _TornError("record header cut short")
        op = data[pos]
        (length,) = struct.unpack_from("<Q", data, pos + 1)
        if not 0 < op <= MAX_OPCODE:
            raise _TornError(f"invalid opcode 0x{op:02x}")
        end = pos + 9 + length
        if end > len(data):
            raise _TornError("record cut short")
        yield op, data[pos + 9 : end], end
        pos = end


def _decompress(compression: str, payload: memoryview, size: int) -> memoryview:
    if compression == "":
        return payload
    if compression == "zstd":
        try:
            from compression import zstd  # type: ignore[import-not-found]  # Python >= 3.14
        except ImportError:
            from backports import zstd  # type: ignore[no-redef]  # what rosbags depends on
        out = zstd.decompress(bytes(payload))
    elif compression == "lz4":
        import lz4.frame  # type: ignore[import-not-found]

        out = lz4.frame.decompress(bytes(payload))
    else:
        raise _TornError(f"unsupported chunk compression {compression!r}")
    if len(out) != size:
        raise _TornError("chunk size mismatch")
    return memoryview(out)


def _chunk_records(body: memoryview) -> list[tuple[int, memoryview]]:
    """Validate a chunk and return its inner records (all or nothing)."""
    buf = _Buf(body)
    buf.take(16)  # message start/end time
    size = buf.u64()
    crc = buf.u32()
    compression = buf.string()
    payload = buf.take(buf.u64())
    inner = _decompress(compression, payload, size)
    if crc and zlib.crc32(inner) != crc:
        raise _TornError("chunk CRC mismatch")
    return [(op, rec) for op, rec, _ in _records(inner, 0)]


class _Scanner:
    """Collects schemas/channels and hands complete messages to the writer."""

    def __init__(self, out: BagWriter, result: RecoverResult) -> None:
        self.out = out
        self.result = result
        self.handles: dict[tuple[str, str, str], int] = {}
        self.types = get_typestore(Stores.EMPTY)  # hashes come from the embedded definitions

    def scan_file(self, path: Path) -> None:
        schemas: dict[int, _Schema] = {}
        channels: dict[int, _Channel] = {}
        size = path.stat().st_size
        if size < len(MAGIC):
            self.result.dropped_bytes += size
            return
        # Read whole: recordings here are tens of MB; an mmap would pin exported views.
        good_end = self._scan(memoryview(path.read_bytes()), schemas, channels)
        self.result.dropped_bytes += size - good_end

    def _scan(self, data: memoryview, schemas: dict[int, _Schema], channels: dict[int, _Channel]) -> int:
        """Return the offset just past the last complete record."""
        if bytes(data[:8]) != MAGIC:
            raise BagError(self.result.bag_dir, "not an MCAP file (bad magic); nothing recovered")
        good_end = 8
        try:
            for op, body, end in _records(data, 8):
                if op in (OP_FOOTER, OP_DATA_END):
                    return len(data)  # the data section ended cleanly
                if op == OP_CHUNK:
                    inner = _chunk_records(body)  # validated before any message is written
                    for iop, ibody in inner:
                        self._record(iop, _Buf(ibody), schemas, channels)
                else:
                    self._record(op, _Buf(body), schemas, channels)
                good_end = end
        except _TornError:
            pass
        return good_end

    def _record(self, op: int, buf: _Buf, schemas: dict[int, _Schema], channels: dict[int, _Channel]) -> None:
        if op == OP_SCHEMA:
            sid = buf.u16()
            name, encoding = buf.string(), buf.string()
            schemas[sid] = _Schema(name, encoding, str(buf.take(buf.u32()), "utf-8"))
        elif op == OP_CHANNEL:
            cid, sid = buf.u16(), buf.u16()
            channels[cid] = _Channel(sid, buf.string(), buf.string(), buf.str_map())
        elif op == OP_MESSAGE:
            cid = buf.u16()
            buf.take(4)  # sequence
            log_time = buf.u64()
            buf.take(8)  # publish time
            payload = buf.data[buf.pos :]
            handle = self._handle(cid, schemas, channels)
            self.out.write_raw(handle, log_time, bytes(payload))
            res = self.result
            topic = channels[cid].topic
            res.topics[topic] = res.topics.get(topic, 0) + 1
            if res.message_count == 0:
                res.start_ns = res.end_ns = log_time
            res.start_ns, res.end_ns = min(res.start_ns, log_time), max(res.end_ns, log_time)
            res.message_count += 1

    def _handle(self, cid: int, schemas: dict[int, _Schema], channels: dict[int, _Channel]) -> int:
        chan = channels.get(cid)
        if chan is None or chan.schema_id not in schemas:
            raise _TornError(f"message on unknown channel {cid}")
        schema = schemas[chan.schema_id]
        qos = chan.metadata.get("offered_qos_profiles", "")
        key = (chan.topic, schema.name, qos)
        if key not in self.handles:
            if schema.encoding != "ros2msg":
                raise _TornError(f"schema encoding {schema.encoding!r} not supported by recovery")
            self.types.register(get_types_from_msg(schema.data, schema.name))
            self.handles[key] = self.out.add_topic(
                chan.topic,
                schema.name,
                qos or None,
                msgdef=schema.data,
                rihs01=self.types.hash_rihs01(schema.name),
            )
        return self.handles[key]


def _aside(path: Path) -> Path:
    """Rename ``path`` to ``<path>.damaged`` (numbered if taken) and return the new path."""
    target = path.with_name(path.name + ".damaged")
    n = 1
    while target.exists():
        target = path.with_name(f"{path.name}.damaged.{n}")
        n += 1
    path.rename(target)
    return target


def recover_bag(bag: Path | str) -> RecoverResult:
    """Make a killed recording readable; a bag that already opens is left untouched (status "ok")."""
    bag_dir = bag_dir_of(bag)
    meta = bag_dir / "metadata.yaml"
    if meta.is_file():
        try:
            with open_reader(bag_dir):
                return RecoverResult(bag_dir, "ok")
        except BagError:
            pass  # metadata present but the MCAP is damaged: rebuild both
    sources = sorted(bag_dir.glob("*.mcap"))
    if sources:
        damaged = [_aside(p) for p in sources]
    else:
        # A previous recovery was interrupted after renaming: start again from the originals.
        damaged = sorted(bag_dir.glob("*.mcap.damaged"))
        if not damaged:
            raise BagError(bag_dir, "nothing to recover (no .mcap file)")
    if meta.is_file():
        _aside(meta)

    result = RecoverResult(bag_dir, "recovered", damaged_files=damaged)
    tmp_root = bag_dir / ".recover"
    if tmp_root.exists():
        shutil.rmtree(tmp_root)  # only ever holds output of an interrupted recovery
    tmp = tmp_root / bag_dir.name
    with BagWriter(tmp, flush_period_ns=2**62) as out:
        scanner = _Scanner(out, result)
        for path in damaged:
            scanner.scan_file(path)
    fresh = bag_dir / f"{bag_dir.name}.mcap"
    if fresh.exists():
        raise BagError(bag_dir, f"{fresh.name} exists; recovered bag left in {tmp}")
    (tmp / fresh.name).rename(fresh)
    (tmp / "metadata.yaml").rename(meta)  # last: its presence marks the bag complete
    tmp.rmdir()
    tmp_root.rmdir()
    return result

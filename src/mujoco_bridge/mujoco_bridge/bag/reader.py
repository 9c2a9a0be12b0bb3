"""Reading rosbag2 bags (via rosbags AnyReader) with one-line diagnoses for broken ones."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.rosbag2 import ReaderError

from mujoco_bridge.core.errors import ConfigError

RECOVER_HINT = "run `tfs bag recover {bag}`"


class BagError(ConfigError):
    """A bag is missing, empty or damaged; ``str(err)`` is one line: ``<bag>: <reason>``."""

    def __init__(self, bag: Path | str, reason: str) -> None:
        super().__init__(str(bag), "bag", reason)

    def __str__(self) -> str:
        return f"{self.source}: {self.reason}"


def bag_dir_of(bag: Path | str) -> Path:
    """The bag directory for a path naming the directory or one of its files."""
    path = Path(bag)
    if not path.exists():
        raise BagError(path, "no such bag (path does not exist)")
    return path.parent if path.is_file() else path


def diagnose(bag: Path | str) -> Path:
    """Check the bag's structure without opening it; returns its directory or raises BagError."""
    bag_dir = bag_dir_of(bag)
    if (bag_dir / "metadata.yaml").is_file():
        return bag_dir
    hint = RECOVER_HINT.format(bag=bag_dir)
    mcaps = sorted(bag_dir.glob("*.mcap"))
    if mcaps:
        if all(p.stat().st_size == 0 for p in mcaps):
            raise BagError(bag_dir, f"empty bag: {mcaps[0].name} has 0 bytes and there is no metadata.yaml")
        raise BagError(bag_dir, f"no metadata.yaml: the recorder did not close the bag (killed?); {hint}")
    if sorted(bag_dir.glob("*.mcap.damaged")):
        reason = "no metadata.yaml, only a *.mcap.damaged file (recovery interrupted?)"
        raise BagError(bag_dir, f"{reason}; {hint}")
    raise BagError(bag_dir, "not a rosbag2 bag (no metadata.yaml and no .mcap file)")


def _reason(err: BaseException, bag_dir: Path) -> str:
    """Turn a rosbags error into a user-facing reason."""
    text = str(err.args[0]) if err.args else str(err)
    hint = RECOVER_HINT.format(bag=bag_dir)
    if "end magic" in text or "Invalid MCAP footer" in text:
        return f"truncated MCAP file (no footer/summary); {hint}"
    if "seems to be empty" in text:
        return "empty MCAP file (0 bytes)"
    if "missing" in text and "database files" in text:
        return f"a file listed in metadata.yaml is missing ({text})"
    return f"unreadable bag: {text}"


@contextmanager
def open_reader(bag: Path | str) -> Iterator[AnyReader]:
    """Open a bag with rosbags AnyReader; any rosbags failure becomes a one-line BagError."""
    bag_dir = diagnose(bag)
    reader = AnyReader([bag_dir])
    try:
        reader.open()
    except (AnyReaderError, ReaderError, FileNotFoundError, ValueError, KeyError) as err:
        raise BagError(bag_dir, _reason(err, bag_dir)) from None
    try:
        yield reader
    finally:
        reader.close()


def open_messages(
    bag: Path | str, topics: Iterable[str] | None = None
) -> Iterator[tuple[str, str, int, object]]:
    """Yield ``(topic, msgtype, timestamp_ns, msg)`` in log-time order, deserialized by rosbags."""
    wanted = None if topics is None else set(topics)
    with open_reader(bag) as reader:
        conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
        if not conns:
            return
        for conn, timestamp, raw in reader.messages(connections=conns):
            yield conn.topic, conn.msgtype, timestamp, reader.deserialize(raw, conn.msgtype)


def bag_info(bag: Path | str) -> dict[str, Any]:
    """Summary like ``ros2 bag info``: files, size, start/end/duration, counts per topic.

    Raises BagError for missing, damaged or empty (no messages) bags.
    """
    bag_dir = diagnose(bag)
    with open_reader(bag_dir) as reader:
        count = reader.message_count
        if count == 0:
            raise BagError(bag_dir, "empty bag: it holds no messages")
        start = reader.start_time
        end = reader.end_time - 1  # rosbags reports end as one past the newest message
        topics = [
            {
                "name": name,
                "type": info.msgtype,
                "count": info.msgcount,
                "serialization_format": info.connections[0].ext.serialization_format,  # type: ignore[union-attr]
            }
            for name, info in sorted(reader.topics.items())
        ]
    files = sorted(bag_dir.glob("*.mcap"))
    return {
        "path": str(bag_dir),
        "storage": "mcap",
        "files": [p.name for p in files],
        "size_bytes": sum(p.stat().st_size for p in files),
        "start_ns": start,
        "end_ns": end,
        "duration_ns": end - start,
        "message_count": count,
        "topic_count": len(topics),
        "topics": topics,
    }


def _stamp(ns: int) -> str:
    when = datetime.fromtimestamp(ns / 1e9, tz=UTC).strftime("%b %d %Y %H:%M:%S.%f")
    return f"{when} ({ns / 1e9:.9f})"


def format_info(info: dict[str, Any]) -> str:
    """Render ``bag_info`` output the way ``ros2 bag info`` lays it out."""
    lines = [
        f"Files:             {', '.join(info['files'])}",
        f"Bag size:          {info['size_bytes'] / 1024:.1f} KiB",
        f"Storage id:        {info['storage']}",
        f"Duration:          {info['duration_ns'] / 1e9:.9f}s",
        f"Start:             {_stamp(info['start_ns'])}",
        f"End:               {_stamp(info['end_ns'])}",
        f"Messages:          {info['message_count']}",
        f"Topic information: {info['topic_count']} topics",
    ]
    for t in info["topics"]:
        lines.append(
            f"  Topic: {t['name']} | Type: {t['type']} | Count: {t['count']}"
            f" | Serialization Format: {t['serialization_format']}"
        )
    return "\n".join(lines)

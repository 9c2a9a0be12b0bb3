"""Many ticks' MCAP Message records built at once: one row of bytes per tick.

A tick of an in-process run writes the same topics with payloads of the same sizes, so
its records (opcode, length, channel, sequence, log and publish time, CDR payload) always
sit at the same columns of a byte row. ``RecordRows`` holds ``capacity`` such rows made
from a template row; a caller writes each payload's stamp and float64 fields into column
slices for all ticks of a block with one numpy assignment each, and
``BagWriter.write_rows`` appends the rows to the pending chunk with their message index.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

MESSAGE_HEAD = struct.Struct("<BQHIQQ")  # opcode 0x05, record length, channel, sequence, log, publish time
MESSAGE_FIXED = 2 + 4 + 8 + 8  # the record length's fixed part (channel .. publish time)
_LOG_TIME = 1 + 8 + 2 + 4  # column of log time in a record (publish time follows it)

U8 = NDArray[np.uint8]


class RecordRows:
    """``capacity`` rows of Message records, one record per (channel, template payload)."""

    def __init__(self, cids: Sequence[int], payloads: Sequence[bytes], capacity: int) -> None:
        if len(cids) != len(payloads) or not cids:
            raise ValueError("one template payload per channel, at least one")
        self.cids = tuple(cids)
        starts, parts, at = [], [], 0
        for cid, payload in zip(cids, payloads, strict=True):
            head = MESSAGE_HEAD.pack(0x05, MESSAGE_FIXED + len(payload), cid, 0, 0, 0)
            starts.append(at)
            parts += [head, payload]
            at += len(head) + len(payload)
        self.width = at
        self.starts = tuple(starts)  # each record's first column
        self.payload_starts = tuple(s + MESSAGE_HEAD.size for s in starts)
        self.payload_sizes = tuple(len(p) for p in payloads)
        row = np.frombuffer(b"".join(parts), np.uint8)
        self.array: U8 = np.tile(row, (capacity, 1))
        # Each record's log and publish time as two uint64 columns (views, unaligned is fine).
        self._times = [self.array[:, s + _LOG_TIME : s + _LOG_TIME + 16].view("<u8") for s in starts]

    def payload(self, k: int) -> U8:
        """Record ``k``'s payload columns, (capacity, size): writable."""
        at = self.payload_starts[k]
        return self.array[:, at : at + self.payload_sizes[k]]

    def payload_floats(self, k: int, offset: int, count: int) -> NDArray[np.float64]:
        """``count`` float64 at byte ``offset`` of record ``k``'s payload, (capacity, count): writable."""
        return self.payload(k)[:, offset : offset + 8 * count].view("<f8")

    def payload_stamp(self, k: int, offset: int) -> NDArray[np.uint32]:
        """A builtin_interfaces/Time (sec, nanosec) at byte ``offset`` of record ``k``'s payload, (capacity, 2)."""
        return self.payload(k)[:, offset : offset + 8].view("<u4")

    def set_times(self, stamps_ns: NDArray[np.int64]) -> None:
        """Log and publish time of every record of the first ``len(stamps_ns)`` rows."""
        n = len(stamps_ns)
        column = stamps_ns[:, None]
        for times in self._times:
            times[:n] = column


def cdr_stamps(stamps_ns: NDArray[np.int64]) -> NDArray[np.uint32]:
    """builtin_interfaces/Time (int32 sec, uint32 nanosec) of each stamp, (n, 2)."""
    out = np.empty((len(stamps_ns), 2), "<u4")
    out[:, 0] = stamps_ns // 1_000_000_000
    out[:, 1] = stamps_ns % 1_000_000_000
    return out

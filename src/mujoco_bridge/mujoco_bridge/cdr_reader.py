"""Reading a per-tick topic's CDR payloads without deserializing them.

The controller takes three sensor messages a tick and the bridge one command. rclpy's
deserialization into message objects cost about a third of the controller's time in a
lockstep graph (py-spy: ``*_convert_to_py`` and the messages' ``__init__``). A sender keeps a
topic's shape from tick to tick (names, frame id, array lengths), so once one payload has
passed the full check (deserialized and validated by the node) its structure is learned:
a later payload of the same length whose structural bytes (length prefixes and strings,
the analysis walker's ``structure`` mask; padding is not compared, serializers leave it
uninitialised) equal the learned ones has the same names and lengths, and only its stamp
and float64 fields are read, as views into it. Any other payload gives None: the node
deserializes and checks it in full, as before.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.analysis.series import payload_layout

_STAMP = struct.Struct("<iI")


class LearnedLayout:
    """The stamp and some float64 fields of payloads shaped like one learned example."""

    def __init__(self, msgtype: str, fields: Sequence[str]) -> None:
        self.msgtype = msgtype
        self.field_names = tuple(fields)
        self._length = -1
        self._stamp_offset = 0
        self._structure_index: NDArray[np.intp] = np.zeros(0, dtype=np.intp)
        self._structure = b""
        self._fields: tuple[tuple[int, int], ...] = ()

    @property
    def learned(self) -> bool:
        return self._length >= 0

    def learn(self, raw: bytes) -> None:
        """Take ``raw`` (a payload the caller has checked in full) as the shape to read."""
        layout = payload_layout(raw, self.msgtype)
        missing = [f for f in self.field_names if f not in layout.offsets]
        if missing:
            raise ValueError(f"{self.msgtype} has no float64 field {missing}")
        self._stamp_offset = layout.stamp
        self._structure_index = np.flatnonzero(layout.structure)
        self._structure = np.frombuffer(raw, np.uint8)[self._structure_index].tobytes()
        self._fields = tuple((layout.offsets[f][0], layout.offsets[f][1]) for f in self.field_names)
        self._length = len(raw)

    def read(self, raw: bytes) -> tuple[int, tuple[NDArray[np.float64], ...]] | None:
        """(stamp in ns, the fields in the order given) if ``raw`` has the learned shape, else None."""
        if len(raw) != self._length:
            return None
        if np.frombuffer(raw, np.uint8)[self._structure_index].tobytes() != self._structure:
            return None
        sec, nsec = _STAMP.unpack_from(raw, self._stamp_offset)
        return sec * 1_000_000_000 + nsec, tuple(np.frombuffer(raw, "<f8", n, off) for off, n in self._fields)

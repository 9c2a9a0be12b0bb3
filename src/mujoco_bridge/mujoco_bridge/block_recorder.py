"""An in-process run's per-tick topics recorded a block of ticks at a time.

Per tick, ``InprocRecorder.record_raw`` costs a recorded in-process tick more than the
simulation and the controller together: a GroundTruth, a payload per topic (a stamp and a
numpy assignment per field) and an MCAP record each, all in Python. Here a tick only copies
its raw arrays (the reading, the MjData arrays ground truth is made from, the command and the
reference) into rows; once per block, every topic's payload fields are written for all the
block's ticks with one numpy assignment each, into MCAP records laid out as rows
(``bag.rows``). The bytes are those of the per-tick path: the same templates
(``state_cdr``), the same topic order within a tick, /tf at the same ticks
(``tfs_controller`` ``test_block_recording.py`` compares the two bags message by message).

The composed graph (``tfs_composed``) records the bridge's and the controller's per-tick topics
the same way into its recorder node's bag (``Recorder.record_by_blocks``); there a tick's state
can go out without a command (the controller still waiting for its pattern, then the state sent
again), which a block holds as a tick of its own layout.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.bag.rows import RecordRows, cdr_stamps
from mujoco_bridge.core.sim import BipedSim, reading_size, reading_views
from mujoco_bridge.core.truth_block import TruthBlock
from mujoco_bridge.inproc_recorder import InprocRecorder
from mujoco_bridge.state_cdr import Fill, JointStateCdr, PayloadTemplate, StateCdr
from mujoco_bridge.state_msgs import JOINT_COMMANDS, PUSH, REFERENCE

BLOCK_TICKS = 100  # 0.1 s at 1 kHz: a crash loses at most the bag's flush period plus this
# A tick's records: the state and ground truth only, then with the command, then with the reference too.
STATE_ONLY, WITH_COMMAND, WITH_REFERENCE = 0, 1, 2

# The per-tick push fill makes a tuple of one float; a block needs (n, 3).
_BLOCK_FILLS: dict[str, dict[str, Fill]] = {PUSH.name: {"force": lambda g: np.multiply.outer(g.push_force_n,
                                                                                             (1.0, 0.0, 0.0))}}


class BlockRecorder:
    """Records the bridge's state and ground truth, the command and the reference of each tick
    of ``sim`` into ``recorder``'s bag: ``capture_state`` before the controller runs, then
    ``capture_command``; ``close`` writes what is left and closes the bag.

    ``recorder``: an ``InprocRecorder``, or anything with its ``writer``, ``tf``, ``handle(topic)``
    and ``write_pending()`` (the composed graph's ``Recorder`` node)."""

    def __init__(self, recorder: InprocRecorder | Any, sim: BipedSim, block_ticks: int = BLOCK_TICKS) -> None:
        if block_ticks < 1:
            raise ValueError(f"block_ticks must be >= 1, got {block_ticks}")
        self.recorder, self.sim = recorder, sim
        names = sim.joint_names
        self._n_joints = n = len(names)
        self._names = list(names)
        cap = self.capacity = block_ticks
        self.stamps = np.zeros(cap, np.int64)
        self.reading = np.zeros((cap, reading_size(n)))
        self.truth = TruthBlock(sim, cap)
        self.tau = np.zeros((cap, n))
        self.q_ref = np.zeros((cap, n))
        self.qd_ref = np.zeros((cap, n))
        self._kind: int | None = None  # the block's layout (STATE_ONLY ...), set by its first tick
        self.n = 0  # complete ticks in the block
        self._open = False  # row n holds a state without its command yet
        state = StateCdr(sim)
        cmd = JointStateCdr(names, ("effort",)).template
        ref = JointStateCdr(names, ("position", "velocity")).template
        entries: list[tuple[Any, PayloadTemplate, str]] = [
            *((t, p, "state") for t, p in state.state_templates),
            *((t, p, "truth") for t, p in state.truth_templates),
        ]
        self._tf_before = len(entries)  # /tf after ground truth
        command = [*entries, (JOINT_COMMANDS, cmd, "cmd")]
        self._layouts = {STATE_ONLY: entries, WITH_COMMAND: command,
                         WITH_REFERENCE: [*command, (REFERENCE, ref, "ref")]}
        writer = recorder.writer
        self._rows = {
            kind: RecordRows([writer.cid(recorder.handle(t)) for t, _, _ in layout],
                             [p.template for _, p, _ in layout], cap)
            for kind, layout in self._layouts.items()
        }
        # Per layout and record: its source, its stamp's columns, and each field's float64
        # columns with the fill that makes them (views into the rows, made once).
        self._fills = {
            kind: [
                (key, rows.payload_stamp(k, template.stamp_offset),
                 [(rows.payload_floats(k, offset, count), count, _BLOCK_FILLS.get(topic.name, {}).get(name, fill))
                  for name, offset, count, fill in template.field_layout])
                for k, (topic, template, key) in enumerate(self._layouts[kind])
            ]
            for kind, rows in self._rows.items()
        }

    @property
    def tick_open(self) -> bool:
        """A state is captured and its command is not yet."""
        return self._open

    def capture_state(self, stamp_ns: int) -> None:
        """This tick's stamp, ``sim.sense()``'s reading (read just before) and the MjData ground truth
        needs. A state captured again before any command (sent again) ends the tick before as
        state only, as the per-tick path records both."""
        if self._open:
            self._end_tick(STATE_ONLY)
        i = self.n
        self.stamps[i] = stamp_ns
        self.reading[i] = self.sim.reading_flat
        self.truth.capture(i)
        self._open = True

    def capture_command(self, tau: NDArray[np.float64], q_ref: NDArray[np.float64] | None = None,
                        qd_ref: NDArray[np.float64] | None = None) -> None:
        """The tick's command, and its reference when the controller has one; ends the tick."""
        if not self._open:
            raise RuntimeError("capture_command without the tick's capture_state")
        i = self.n
        self.tau[i] = tau
        if q_ref is not None:
            self.q_ref[i] = q_ref
            self.qd_ref[i] = qd_ref
        self._end_tick(WITH_COMMAND if q_ref is None else WITH_REFERENCE)

    def _end_tick(self, kind: int) -> None:
        i = self.n
        self._open = False
        if self._kind is not None and kind != self._kind:
            self._write(i)  # a block holds one layout: the ticks before go now
            self._move(i, 0)
            i = 0
        self._kind = kind
        self.n = i + 1
        if self.n == self.capacity:
            self.flush()

    def flush(self) -> None:
        """Write the complete ticks captured (a state still waiting for its command stays)."""
        if self.n:
            self._write(self.n)
            if self._open:
                self._move(self.n, 0)
        self.n = 0
        self._kind = None

    def finish(self) -> None:
        """Write everything captured: a state still without its command as state only."""
        if self._open:
            self._end_tick(STATE_ONLY)
        self.flush()

    def close(self) -> None:
        self.finish()
        self.recorder.close()

    def _move(self, src: int, dst: int) -> None:
        for a in (self.stamps, self.reading, self.tau, self.q_ref, self.qd_ref):
            a[dst] = a[src]
        self.truth.move(src, dst)

    def _write(self, n: int) -> None:
        kind = self._kind
        assert kind is not None  # set by the block's first complete tick
        rows, stamps = self._rows[kind], self.stamps[:n]
        reading = reading_views(self.reading[:n], self._n_joints)
        truth = self.truth.truth(n)
        sources = {"state": reading, "truth": truth, "cmd": (self.tau[:n],),
                   "ref": (self.q_ref[:n], self.qd_ref[:n])}
        rows.set_times(stamps)
        cdr_stamp = cdr_stamps(stamps)
        for key, stamp_columns, fields in self._fills[kind]:
            stamp_columns[:n] = cdr_stamp
            source = sources[key]
            for columns, count, fill in fields:
                columns[:n] = np.reshape(fill(source), (n, count))
        self.recorder.write_pending()
        self.recorder.writer.write_rows(rows, stamps, self._tf(stamps, reading.joint_position_rad, truth),
                                        insert_before=self._tf_before)

    def _tf(self, stamps: NDArray[np.int64], joints: NDArray[np.float64], truth: Any) \
            -> dict[int, list[tuple[int, bytes]]]:
        """/tf (and /robot_description once) at the ticks the per-tick path writes them."""
        tf = self.recorder.tf
        if tf is None:
            return {}
        return tf.trees(stamps, self._names, joints, truth.trunk_position_m, truth.trunk_quat_wxyz[:, [1, 2, 3, 0]])

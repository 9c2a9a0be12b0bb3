"""When the graph's controller may go on after a gait event: the lockstep held for the decisions.

In process a gait event's decisions (the supervisor's at touch-downs and X = 0, a learner's at
touch-downs) change the pattern from the next tick. In the graph they travel: a decider reads
``/gait_events`` and sends its change through ``/tfs_pattern_gen``'s parameter service, which
publishes ``/tfs_pattern``. So after an event the controller holds its next tick until what it
awaits is in:

- a learner's decision: one ``/tfs_pattern`` (the agent sends at every touch-down, even an
  unchanged value);
- the supervisor's: its acknowledgement of the event (``/tfs_supervisor/decision``), sent once
  its change was accepted or when there was none, and for an accepted change one ``/tfs_pattern``
  more, and the stance phase shift that goes with it when the acknowledgement says there is one
  (the three come on three topics, in no set order).

The hold is bounded (wall time): a decider that does not answer in time is taken for gone, the
tick goes on with the pattern it has, and no later event waits for that decider until it is heard
from again (a learner's pattern, a supervisor's acknowledgement). Pure: the node feeds it.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class GateCounts:
    awaited: int = 0  # events held for
    learner_timeouts: int = 0
    supervisor_timeouts: int = 0
    longest_hold_s: float = 0.0  # wall time, the longest a tick waited (sizes the waits)


class DecisionGate:
    def __init__(self, learner_wait_s: float = 0.0, supervisor_wait_s: float = 0.0) -> None:
        self.learner_wait_s = learner_wait_s
        self.supervisor_wait_s = supervisor_wait_s
        self.counts = GateCounts()
        self.learner_lost = False
        self.supervisor_lost = False
        self._since: float | None = None  # wall time the hold began; None: not holding
        self._stamp_ns = -1  # the event held for
        self._deadline_s = 0.0
        self._patterns_needed = 0
        self._patterns = 0
        self._shifts_needed = 0
        self._shifts = 0
        self._need_learner = False
        self._need_ack = False

    def open(self, stamp_ns: int, now_s: float, learner_decides: bool, supervisor_decides: bool) -> None:
        """An event at ``stamp_ns`` was published; who decides at it."""
        self._need_learner = learner_decides and self.learner_wait_s > 0.0 and not self.learner_lost
        self._need_ack = supervisor_decides and self.supervisor_wait_s > 0.0 and not self.supervisor_lost
        self._since = None
        if not (self._need_learner or self._need_ack):
            return
        self._since = now_s
        self._stamp_ns = stamp_ns
        self._patterns = 0
        self._patterns_needed = int(self._need_learner)
        self._shifts = 0
        self._shifts_needed = 0
        self._deadline_s = max(self.learner_wait_s if self._need_learner else 0.0,
                               self.supervisor_wait_s if self._need_ack else 0.0)
        self.counts.awaited += 1

    def on_pattern(self) -> None:
        """A /tfs_pattern came in."""
        self.learner_lost = False
        self._patterns += 1

    def on_shift(self) -> None:
        """A stance phase shift came in."""
        self._shifts += 1

    def on_ack(self, stamp_ns: int, changed: bool, shift: bool = False) -> None:
        """The supervisor's acknowledgement of the event at ``stamp_ns`` (``changed``: a change of
        its was accepted, so a /tfs_pattern comes with it; ``shift``: and a phase shift)."""
        self.supervisor_lost = False
        if self._since is not None and self._need_ack and stamp_ns == self._stamp_ns:
            self._need_ack = False
            self._patterns_needed += int(changed)
            self._shifts_needed = int(changed and shift)

    def holding(self, now_s: float) -> bool:
        """Whether the tick after the event must still wait: False once everything is in, or at
        the deadline (the decider still missing is then marked lost and counted)."""
        if self._since is None:
            return False
        held_s = now_s - self._since
        if not self._need_ack and self._patterns >= self._patterns_needed and self._shifts >= self._shifts_needed:
            self._release(held_s)
            return False
        if held_s <= self._deadline_s:
            return True
        if self._need_ack:
            self.counts.supervisor_timeouts += 1
            self.supervisor_lost = True
        if self._need_learner and self._patterns < 1:
            self.counts.learner_timeouts += 1
            self.learner_lost = True
        self._release(held_s)
        return False

    def _release(self, held_s: float) -> None:
        self._since = None
        self.counts.longest_hold_s = max(self.counts.longest_hold_s, held_s)

"""The controller's hold after a gait event (core.decision_gate): released when the decisions are
in, bounded in wall time, and no waiting for a decider that has gone until it is heard from."""

from __future__ import annotations

import pytest

from tfs_controller.core.decision_gate import DecisionGate

T = 5_000_000  # the event's stamp (ns)


def test_nothing_awaited_holds_nothing() -> None:
    gate = DecisionGate(0.0, 0.0)
    gate.open(T, 0.0, learner_decides=True, supervisor_decides=True)
    assert not gate.holding(0.0) and gate.counts.awaited == 0


def test_the_supervisors_none_releases_the_tick() -> None:
    gate = DecisionGate(0.0, 0.08)
    gate.open(T, 0.0, learner_decides=False, supervisor_decides=True)
    assert gate.holding(0.01)
    gate.on_ack(T - 1, changed=False)  # another event's
    assert gate.holding(0.01)
    gate.on_ack(T, changed=False)
    assert not gate.holding(0.01) and gate.counts.supervisor_timeouts == 0


def test_an_accepted_change_waits_for_its_pattern_too() -> None:
    gate = DecisionGate(0.0, 0.08)
    gate.open(T, 0.0, learner_decides=False, supervisor_decides=True)
    gate.on_ack(T, changed=True)
    assert gate.holding(0.02)
    gate.on_pattern()
    assert not gate.holding(0.02)


def test_a_pattern_before_the_acknowledgement_counts() -> None:
    gate = DecisionGate(0.0, 0.08)
    gate.open(T, 0.0, learner_decides=False, supervisor_decides=True)
    gate.on_pattern()  # the change's /tfs_pattern overtook the acknowledgement
    assert gate.holding(0.01)
    gate.on_ack(T, changed=True)
    assert not gate.holding(0.01)


def test_a_learner_and_the_supervisor_both_changing_need_two_patterns() -> None:
    gate = DecisionGate(0.08, 0.08)
    gate.open(T, 0.0, learner_decides=True, supervisor_decides=True)
    gate.on_pattern()
    gate.on_ack(T, changed=True)
    assert gate.holding(0.01)
    gate.on_pattern()
    assert not gate.holding(0.01)


def test_a_silent_supervisor_times_out_once_and_is_not_awaited_until_heard_from() -> None:
    gate = DecisionGate(0.0, 0.08)
    gate.open(T, 0.0, learner_decides=False, supervisor_decides=True)
    assert gate.holding(0.08)
    assert not gate.holding(0.081)
    assert gate.counts.supervisor_timeouts == 1 and gate.supervisor_lost
    gate.open(T + 1, 1.0, learner_decides=False, supervisor_decides=True)
    assert not gate.holding(1.0) and gate.counts.awaited == 1
    gate.on_ack(T, changed=False)  # heard from again
    gate.open(T + 2, 2.0, learner_decides=False, supervisor_decides=True)
    assert gate.holding(2.0) and gate.counts.awaited == 2


def test_a_silent_learner_times_out_and_a_pattern_brings_it_back() -> None:
    gate = DecisionGate(0.08, 0.0)
    gate.open(T, 0.0, learner_decides=True, supervisor_decides=True)
    assert gate.holding(0.05) and not gate.holding(0.09)
    assert gate.counts.learner_timeouts == 1 and gate.learner_lost
    gate.open(T + 1, 1.0, learner_decides=True, supervisor_decides=False)
    assert not gate.holding(1.0)
    gate.on_pattern()
    gate.open(T + 2, 2.0, learner_decides=True, supervisor_decides=False)
    assert gate.holding(2.0)


def test_a_change_with_a_phase_shift_waits_for_both_in_any_order() -> None:
    for order in (("shift", "pattern"), ("pattern", "shift")):
        gate = DecisionGate(0.0, 0.08)
        gate.open(T, 0.0, learner_decides=False, supervisor_decides=True)
        gate.on_ack(T, changed=True, shift=True)
        getattr(gate, f"on_{order[0]}")()
        assert gate.holding(0.01), order
        getattr(gate, f"on_{order[1]}")()
        assert not gate.holding(0.01), order


def test_the_longest_hold_is_kept() -> None:
    gate = DecisionGate(0.0, 0.08)
    gate.open(T, 1.0, learner_decides=False, supervisor_decides=True)
    gate.on_ack(T, changed=False)
    assert not gate.holding(1.03)
    gate.open(T + 1, 2.0, learner_decides=False, supervisor_decides=True)
    gate.on_ack(T + 1, changed=False)
    assert not gate.holding(2.01)
    assert gate.counts.longest_hold_s == pytest.approx(0.03)

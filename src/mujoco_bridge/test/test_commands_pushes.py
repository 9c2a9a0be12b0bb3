"""Command validation and push schedules."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from mujoco_bridge.core.commands import CommandValidator
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.pushes import Push, PushSchedule, parse_push
from mujoco_bridge.core.robot import JOINT_NAMES

NAMES = list(JOINT_NAMES)


def test_valid_command_is_reordered_to_joint_order() -> None:
    v = CommandValidator(JOINT_NAMES)
    out = v.validate(list(reversed(NAMES)), [6.0, 5.0, 4.0, 3.0, 2.0, 1.0])
    assert out is not None and list(out) == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert v.rejected_total == 0


@pytest.mark.parametrize(
    ("names", "efforts", "reason"),
    [
        ([*NAMES[:-1], "tail"], [0.0] * 6, "unknown_joint"),
        (NAMES, [0.0] * 5, "length_mismatch"),
        (NAMES[:5], [0.0] * 5, "wrong_joint_count"),
        ([NAMES[0], *NAMES[:5]], [0.0] * 6, "duplicate_joint"),
        (NAMES, [0.0, math.nan, 0, 0, 0, 0], "non_finite_effort"),
        (NAMES, [0.0, 0, -math.inf, 0, 0, 0], "non_finite_effort"),
    ],
)
def test_malformed_command_is_dropped_and_counted(names: list[str], efforts: list[float], reason: str) -> None:
    v = CommandValidator(JOINT_NAMES)
    assert v.validate(names, efforts) is None
    assert v.rejected == {reason: 1}


@given(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=6, max_size=6))
def test_a_command_is_applied_exactly_when_every_effort_is_finite(efforts: list[float]) -> None:
    out = CommandValidator(JOINT_NAMES).validate(NAMES, efforts)
    assert (out is not None) == all(math.isfinite(e) for e in efforts)


def test_push_schedule_adds_overlapping_windows_and_ends_exclusive() -> None:
    s = PushSchedule([Push(1.0, 2.0, 20.0), Push(1.5, 3.0, -5.0)])
    assert s.force_at(0.99) == 0.0
    assert s.force_at(1.0) == 20.0
    assert s.force_at(1.7) == 15.0
    assert s.force_at(2.0) == -5.0
    assert s.force_at(3.0) == 0.0


@pytest.mark.parametrize("text", ["1:2", "a:2:3", "2:1:5", "-1:2:3", "1:2:nan"])
def test_bad_push_text_is_a_config_error(text: str) -> None:
    with pytest.raises(ConfigError, match="--push"):
        parse_push(text)


def test_push_text_round_trip() -> None:
    assert parse_push("2.0:5.0:20") == Push(2.0, 5.0, 20.0)

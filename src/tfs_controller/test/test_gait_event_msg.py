"""/gait_events round trip: every field, unknown values as NaN, malformed messages refused."""

from __future__ import annotations

import pytest

from tfs_controller import gait_event_msg
from tfs_controller.core.stride_state import StepSummary, StrideState
from tfs_controller.core.supervisor import GaitEvent


@pytest.mark.parametrize("period, sole", [(0.71, 0.17), (None, None)])
def test_gait_event_round_trip(period: float | None, sole: float | None) -> None:
    ev = GaitEvent("midstance", 12.345, 1, (0.1, 0.2, -0.3, -0.4, 0.0, 0.3), 0.02, 0.31, period, sole)
    back = gait_event_msg.from_msg(gait_event_msg.to_msg(ev))
    assert back == ev


def test_a_malformed_gait_event_is_refused() -> None:
    msg = gait_event_msg.to_msg(GaitEvent("touchdown", 1.0, 0, (0.0,) * 6, 0.0, 0.0))
    msg.position = list(msg.position)[:-1]
    with pytest.raises(ValueError):
        gait_event_msg.from_msg(msg)
    msg = gait_event_msg.to_msg(GaitEvent("touchdown", 1.0, 0, (0.0,) * 6, 0.0, 0.0))
    msg.header.frame_id = "jump"
    with pytest.raises(ValueError):
        gait_event_msg.from_msg(msg)


@pytest.mark.parametrize("theta, theta_dot", [(0.031, -0.12), (None, None)])
def test_a_3d_gait_event_carries_the_rolling_state(theta: float | None, theta_dot: float | None) -> None:
    ev = GaitEvent("touchdown", 3.2, 0, (0.0,) * 6, 0.01, 0.0, 0.35, None, theta, theta_dot)
    msg = gait_event_msg.to_msg(ev, is_3d=True)
    assert tuple(msg.name) == gait_event_msg.NAMES_3D
    assert gait_event_msg.from_msg(msg) == ev


def test_half_a_rolling_state_is_refused() -> None:
    msg = gait_event_msg.to_msg(GaitEvent("touchdown", 1.0, 0, (0.0,) * 6, 0.0, 0.0, None, None, 0.1, 0.2), True)
    msg.position = [*list(msg.position)[:-1], float("nan")]
    with pytest.raises(ValueError, match="rolling_theta"):
        gait_event_msg.from_msg(msg)


def _stride() -> StrideState:
    return StrideState(0.12, 0.41, -23.5, StepSummary(0.012, 310.0, 0.004, 702))


def test_a_touchdown_with_stride_sensing_carries_the_stride_state() -> None:
    ev = GaitEvent("touchdown", 3.2, 1, (0.0,) * 6, 0.01, 0.0, 0.7, None, stride=_stride())
    msg = gait_event_msg.to_msg(ev)
    assert tuple(msg.name) == gait_event_msg.NAMES_STRIDE
    assert gait_event_msg.from_msg(msg) == ev


@pytest.mark.parametrize("index, value, why", [(-7, float("nan"), "finite"), (-1, -1.0, ">= 0"),
                                               (-1, 2.5, "whole"), (-4, -0.1, ">= 0")])
def test_a_malformed_stride_state_is_refused(index: int, value: float, why: str) -> None:
    msg = gait_event_msg.to_msg(GaitEvent("touchdown", 1.0, 0, (0.0,) * 6, 0.0, 0.0, stride=_stride()))
    position = list(msg.position)
    position[index] = value
    msg.position = position
    with pytest.raises(ValueError, match=why):
        gait_event_msg.from_msg(msg)


def test_only_a_touchdown_carries_the_stride_state() -> None:
    msg = gait_event_msg.to_msg(GaitEvent("touchdown", 1.0, 0, (0.0,) * 6, 0.0, 0.0, stride=_stride()))
    msg.header.frame_id = "midstance"
    with pytest.raises(ValueError, match="only a touch-down"):
        gait_event_msg.from_msg(msg)

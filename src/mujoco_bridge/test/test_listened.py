"""Lazy publishing: only publishers with a subscriber are live, recounted every N calls."""

from __future__ import annotations

import pytest

from mujoco_bridge.listened import Listened


class FakePublisher:
    def __init__(self, subscribers: int) -> None:
        self.subscribers = subscribers
        self.counted = 0

    def get_subscription_count(self) -> int:
        self.counted += 1
        return self.subscribers


def test_only_subscribed_publishers_are_live_and_a_new_subscriber_is_seen_at_the_next_count() -> None:
    heard, unheard = FakePublisher(2), FakePublisher(0)
    listened = Listened({"/a": heard, "/b": unheard}, refresh_every=3)  # type: ignore[dict-item]
    assert listened.live() == {"/a": heard}  # the first call counts
    unheard.subscribers = 1
    assert listened.live() == {"/a": heard} and listened.live() == {"/a": heard}  # not counted again yet
    assert listened.live() == {"/a": heard, "/b": unheard}  # the fourth call counts
    assert (heard.counted, unheard.counted) == (2, 2)
    heard.subscribers = 0
    assert listened.refresh() == {"/b": unheard}


def test_a_refresh_period_below_one_call_is_refused() -> None:
    with pytest.raises(ValueError, match="refresh_every"):
        Listened({}, refresh_every=0)

"""Per-tick publishers that send only while something subscribes (lazy publishing).

A topic nobody subscribes to still costs rclpy and Fast DDS about 5 us a publish here (the
serialized payload handed to the writer's history). In a composed graph most per-tick topics
have no subscriber at all (the recorder in the same process takes them by call), so a tick paid
for ten sends to nobody. Like image_transport's lazy publishers and the drivers that test
``get_subscription_count()`` before publishing, ``Listened`` asks each publisher for its
matched subscriptions every ``refresh_every`` calls (10 ms of a 1 kHz tick) and sends only
where there is one. A subscriber that matches in between gets the topic from the next refresh
on: the same as having joined up to ``refresh_every`` ticks later, which a volatile topic
never promised otherwise. Counting is 2.5 us a publisher; once every ten ticks.
"""

from __future__ import annotations

from collections.abc import Mapping

from rclpy.publisher import Publisher

REFRESH_EVERY = 10  # calls (ticks) between subscription counts


class Listened:
    """``live()``: the publishers of ``publishers`` (topic -> Publisher) with a subscriber."""

    def __init__(self, publishers: Mapping[str, Publisher], refresh_every: int = REFRESH_EVERY) -> None:
        if refresh_every < 1:
            raise ValueError(f"refresh_every must be >= 1, got {refresh_every}")
        self.publishers = dict(publishers)
        self.refresh_every = refresh_every
        self._calls = 0
        self._live: dict[str, Publisher] = {}

    def refresh(self) -> dict[str, Publisher]:
        """Count the subscriptions now; the publishers that have one."""
        self._live = {name: pub for name, pub in self.publishers.items() if pub.get_subscription_count() > 0}
        return self._live

    def live(self) -> dict[str, Publisher]:
        """The publishers with a subscriber, counted again every ``refresh_every`` calls (the first
        call counts)."""
        calls = self._calls
        self._calls = calls + 1
        if calls % self.refresh_every == 0:
            return self.refresh()
        return self._live

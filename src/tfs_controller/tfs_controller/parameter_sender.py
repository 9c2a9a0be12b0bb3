"""Parameter changes a node decides, sent to another node's standard parameter services.

What /tfs_supervisor and /tfs_balance_agent do with their decisions (rclpy plumbing only):
- before the target is discovered (a slow start on a loaded machine) a request would go to no
  server and never be answered: the changes are held, the latest value of each, and sent once its
  services appear;
- once seen, a target whose services have gone (the node died) refuses at once, and a request
  unanswered for ``REPLY_TIMEOUT_S`` of wall time is refused: a killed node is still listed by DDS
  until its lease ends (20 s) and would never reply;
- a refusal is counted and logged with its reason; the walk goes on with the last pattern.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from typing import Any

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient

REPLY_TIMEOUT_S = 1.0  # wall time; a live node answers within milliseconds


class ParameterSender:
    """Sends ``{name: value}`` changes to ``target`` atomically (one request, one accepted change)."""

    def __init__(self, node: Node, target: str) -> None:
        self.node = node
        self.target = target
        self.client = AsyncParameterClient(node, target)
        self.refused = 0
        self._seen = False
        self._held: dict[str, float | str] = {}
        self._pending: list[tuple[Any, Mapping[str, float | str], float]] = []  # (future, changes, wall time sent)
        node.create_timer(0.25, self._on_timer, clock=Clock(clock_type=ClockType.STEADY_TIME))

    @property
    def seen(self) -> bool:
        """Whether the target's services have been discovered once."""
        return self._seen

    def send(self, changes: Mapping[str, float | str], on_done: Callable[[bool], None] | None = None) -> bool:
        """Send (or hold) ``changes``; False when refused at once because the target has gone.
        ``on_done(accepted)``: called once the target has answered (or refused, or timed out); for
        a change held until the target is discovered, or refused at once, at once with False."""
        ready = self.client.services_are_ready()
        self._seen |= ready
        if ready and self._held:
            changes, self._held = {**self._held, **changes}, {}
        if not changes:
            return True
        if not self._seen:
            if not self._held:
                self.node.get_logger().warning(f"{self.target} not discovered yet: {changes} held until its "
                                               "parameter services appear")
            self._held.update(changes)
            if on_done is not None:
                on_done(False)  # nothing reaches the target now
            return True
        if not ready:
            self._refuse(changes, "it is not running (no set_parameters service)")
            if on_done is not None:
                on_done(False)
            return False
        future = self.client.set_parameters_atomically([Parameter(k, value=v if isinstance(v, str) else float(v))
                                                             for k, v in changes.items()])
        future.add_done_callback(lambda f, c=changes: self._on_result(f, c, on_done))
        self._pending.append((future, changes, time.monotonic()))
        return True

    def _refuse(self, changes: Mapping[str, float | str], why: str) -> None:
        self.refused += 1
        self.node.get_logger().warning(f"{self.target} refused {changes}: {why}; the controller walks on with "
                                       "the last pattern")

    def _on_timer(self) -> None:
        if self._held and self.client.services_are_ready():
            self.send({})
        now = time.monotonic()
        for future, changes, sent in list(self._pending):
            if future.done():
                self._pending.remove((future, changes, sent))
            elif now - sent > REPLY_TIMEOUT_S:
                self._pending.remove((future, changes, sent))
                future.cancel()
                self._refuse(changes, f"no reply within {REPLY_TIMEOUT_S:g} s, it is not running")

    def _on_result(self, future: Any, changes: Mapping[str, float | str],
                   on_done: Callable[[bool], None] | None) -> None:
        if future.cancelled():
            if on_done is not None:
                on_done(False)
            return
        response = future.result()
        accepted = response is not None and response.result.successful
        if response is not None and not accepted:
            self._refuse(changes, response.result.reason)
        if on_done is not None:
            on_done(accepted)

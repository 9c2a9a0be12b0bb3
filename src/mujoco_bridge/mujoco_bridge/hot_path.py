"""A spin loop that serves the control-tick subscriptions first.

rclpy's executor rebuilds its wait set over every entity of the node (the six
parameter services, timers, the time source...) on each spin, which costs
about 0.5 ms: more than the physics of a tick. In lockstep only one or two
subscriptions carry the tick, so this loop waits on those alone, takes their
messages directly, and lets the executor serve everything else (services,
parameters, timers) every ``housekeeping_period_s``, one callback each time.
Callbacks are the ones the subscriptions were created with, so behaviour
is the executor's.

A node with no hot subscription (the pattern generator, the supervisor, the
learners) has no per-tick traffic but /clock: it waits on everything else it
serves and answers a service request, a reply or a message at once, not at
the next housekeeping. A decision a held tick waits for (``awaited``) is waited
on with the hot subscriptions and taken as it comes.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

from rclpy.executors import Executor, TimeoutException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.subscription import Subscription

CLOCK_TOPIC = "/clock"


class HotPathSpinner:
    def __init__(self, node: Node, hot: Sequence[Subscription], executor: Executor,
                 housekeeping_period_s: float = 0.01, trigger_last: bool = False,
                 drained: Sequence[Subscription] = (), slow_executor: Executor | None = None,
                 slow_every: int = 10, awaited: Callable[[], Sequence[Subscription]] = lambda: ()) -> None:
        """``hot`` may grow later (a recorder subscribing to new topics): it is read each spin.

        ``trigger_last``: the last hot subscription is the tick's trigger, its topic published
        after the others' (the controller's /joint_states): the loop waits on it alone and then
        takes from every hot subscription, one wake-up a tick instead of one per topic. If one
        of the others had nothing yet (DDS keeps no order across topics), the next wait is on
        all of them again.

        ``drained``: subscriptions served at housekeeping only, every message waiting taken (a
        recorder composed with the bridge: its topics are not the tick's); may grow too.
        ``slow_executor``: spun every ``slow_every`` housekeeping periods only (a composed
        recorder's services and timers: its wait set alone costs more than a tick).
        ``awaited()``: subscriptions to wait on too, now (a controller holding a tick for its
        decision: the acknowledgement, the pattern and the phase shift); each taken as it comes."""
        self.node = node
        self.hot = hot
        self.executor = executor
        self.period_s = housekeeping_period_s
        self.trigger_last = trigger_last
        self._wait_all = True
        self._wait_set: Any = None  # rclpy's C-extension WaitSet (untyped)
        self._wait_set_size = -1
        self._last_housekeeping = 0.0
        self.drained = drained
        self.slow_executor = slow_executor
        self.slow_every = slow_every
        self._housekeepings = 0
        self._drain_set: Any = None
        self._drain_set_size = -1
        self.awaited = awaited

    def housekeeping(self) -> None:
        """Once a housekeeping period: one executor spin, and the drained subscriptions emptied."""
        now = time.monotonic()
        if now - self._last_housekeeping < self.period_s:
            return
        self._last_housekeeping = now
        # One callback: serving all that is ready costs a wait-set build more each time, and the
        # controller's /clock is always ready; what a held tick waits for is awaited instead.
        self.executor.spin_once(timeout_sec=0.0)
        self._housekeepings += 1
        if self.slow_executor is not None and self._housekeepings % self.slow_every == 0:
            self.slow_executor.spin_once(timeout_sec=0.0)
        if not self.drained:
            return
        if self._drain_set_size != len(self.drained):
            self._drain_set_size = len(self.drained)
            self._drain_set = _rclpy.WaitSet(self._drain_set_size, 0, 0, 0, 0, 0, self.node.context.handle)
        ws = self._drain_set
        ws.clear_entities()
        for sub in self.drained:
            with sub.handle:
                ws.add_subscription(sub.handle)
        ws.wait(0)
        ready = ws.get_ready_entities("subscription")
        for sub in self.drained:
            if sub.handle.pointer in ready:
                while take_one(sub):
                    pass

    def spin_once(self, timeout_s: float) -> None:
        """Wait up to ``timeout_s`` (never longer than the housekeeping period) for a hot message."""
        self.housekeeping()
        hot = self.hot
        awaited = self.awaited()
        if not hot and not awaited:
            self._wait_idle(min(timeout_s, self.period_s))
            return
        size = len(hot) + len(awaited)
        if self._wait_set_size != size:
            self._wait_set_size = size
            self._wait_set = _rclpy.WaitSet(size, 0, 0, 0, 0, 0, self.node.context.handle)
        ws = self._wait_set
        ws.clear_entities()
        for sub in [*(hot if self._wait_all or not self.trigger_last else hot[-1:]), *awaited]:
            with sub.handle:
                ws.add_subscription(sub.handle)
        ws.wait(int(min(timeout_s, self.period_s) * 1e9))
        ready = ws.get_ready_entities("subscription")
        if not ready:
            return
        for sub in awaited:
            if sub.handle.pointer in ready:
                while take_one(sub):
                    pass
        if awaited and not any(sub.handle.pointer in ready for sub in hot):
            return  # only a decision came (without one awaited, what woke the wait was hot)
        if self.trigger_last:
            took = [take_one(sub) for sub in hot]
            self._wait_all = not all(took[:-1])
            return
        for sub in hot:
            if sub.handle.pointer in ready:
                take_one(sub)

    def _wait_idle(self, timeout_s: float) -> None:
        """A node without per-tick traffic: wait on its services, clients and subscriptions (not
        /clock, which comes every tick and is served at housekeeping) and serve what is ready."""
        node = self.node
        subs = [s for s in node.subscriptions if s.topic_name != CLOCK_TOPIC]
        services, clients = list(node.services), list(node.clients)
        ws = _rclpy.WaitSet(len(subs), 0, 0, len(clients), len(services), 0, node.context.handle)
        for sub in subs:
            with sub.handle:
                ws.add_subscription(sub.handle)
        for client in clients:
            with client.handle:
                ws.add_client(client.handle)
        for service in services:
            with service.handle:
                ws.add_service(service.handle)
        ws.wait(int(timeout_s * 1e9))
        if any(ws.get_ready_entities(kind) for kind in ("subscription", "client", "service")):
            serve_ready(self.executor)


def serve_ready(executor: Executor, limit: int = 64) -> None:
    """Run every callback ready now (up to ``limit``; ``spin_once`` runs one): a parameter request
    and its reply, a message, and the /clock that came meanwhile."""
    worked = False
    for _ in range(limit):
        try:
            handler = executor.wait_for_ready_callbacks(timeout_sec=0.0)[0]
        except TimeoutException:  # raised at the end of each zero-timeout wait's work, too
            if not worked:
                return
            worked = False
            continue
        worked = True
        handler()
        if handler.exception() is not None:
            raise handler.exception()


def take_one(sub: Subscription) -> bool:
    """Take one message waiting on ``sub`` and run its callback; whether there was one."""
    with sub.handle:
        taken = sub.handle.take_message(sub.msg_type, sub.raw)
    if taken is None:
        return False
    sub.callback(taken[0])
    return True

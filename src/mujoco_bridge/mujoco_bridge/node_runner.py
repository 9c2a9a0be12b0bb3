"""The ``main()`` every project node shares: start, spin the hot path, stop cleanly.

rclpy's own signal handler shuts the context down under a running callback
(a publish then raises), so nodes install their own: SIGINT/SIGTERM only set
a flag, the loop ends, the node's ``on_exit`` runs (a bag is closed) and the process
leaves without tearing DDS down (``leave``); exit 0. A bad
parameter or robot file at start is one line on stderr and exit 2. A set
request with an unknown parameter type is refused (ros_params.guard_parameter_services)
instead of raising in rclpy's parameter service, which would end the node; a
/clock before the epoch is dropped instead of raising in rclpy's TimeSource.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from collections.abc import Callable, Sequence
from types import FrameType
from typing import NoReturn, TypeVar

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rclpy.subscription import Subscription

from mujoco_bridge.hot_path import HotPathSpinner
from mujoco_bridge.ros_params import guard_parameter_services, guard_sim_clock
from mujoco_bridge.rosenv import ensure_local_dds

N = TypeVar("N", bound=Node)


def init_with_stop_flag(args: list[str]) -> threading.Event:
    """rclpy up with local DDS and our own SIGINT/SIGTERM handling: the returned event is set on
    either signal, and the caller's loop ends (rclpy's handler would shut down under a callback)."""
    ensure_local_dds()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stopping = threading.Event()

    def on_signal(_signum: int, _frame: FrameType | None) -> None:
        stopping.set()

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    return stopping


def run_node(
    name: str,
    make_node: Callable[[], N],
    hot: Callable[[N], Sequence[Subscription]],
    finished: Callable[[N], bool] = lambda _node: False,
    on_finished: Callable[[N, Callable[[float], None]], None] | None = None,
    argv: list[str] | None = None,
    on_exit: Callable[[N], None] | None = None,
    startup_errors: tuple[type[BaseException], ...] = (ValueError,),
    exit_status: Callable[[N], int] | None = None,
    trigger_last: bool = False,
    awaited: Callable[[N], Sequence[Subscription]] = lambda _node: (),
) -> int:
    """Run ``make_node()`` until a signal or ``finished(node)``; then ``on_finished(node, spin)``.

    ``on_exit(node)`` runs however the loop ended, before the process leaves (a
    recorder closes its bag there). ``startup_errors`` raised by ``make_node`` are one
    line on stderr and exit 2. ``exit_status(node)``: the exit code once the loop has ended
    (default 0), e.g. a bridge whose simulation diverged. ``trigger_last``, ``awaited`` (called with
    the node each spin): see HotPathSpinner.
    """
    stopping = init_with_stop_flag(sys.argv if argv is None else argv)
    try:
        node = make_node()
    except startup_errors as err:  # ConfigError included: names the file and field
        print(f"{name}: error: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    guard_parameter_services(node)  # one malformed set request must not kill the node,
    guard_sim_clock(node)  # nor one /clock before the epoch
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = HotPathSpinner(node, hot(node), executor, trigger_last=trigger_last, awaited=lambda: awaited(node))
    try:
        while not stopping.is_set() and not finished(node):
            spinner.spin_once(timeout_s=0.1)
        if not stopping.is_set() and on_finished is not None:
            on_finished(node, lambda seconds: _spin_for(spinner, seconds))
    finally:
        if on_exit is not None:
            on_exit(node)
        status = 0 if exit_status is None else exit_status(node)
    leave(status)


def leave(status: int) -> NoReturn:
    """End the process with ``status`` once a node's work is done, without destroying its DDS entities.

    After a peer was SIGKILLed, Fast DDS 2.14 (Jazzy's) has hung in ``delete_datawriter`` holding
    the GIL (so no Python watchdog could run) and crashed with SIGSEGV in ``rcl_node_fini``: together
    in 3 runs of 15 of tests/test_faults.py's bridge kill, each time after the bag was closed. The
    kernel frees what the process held, as for a killed one; peers drop this participant when its
    lease ends, and a parameter client sees no reply within its timeout (parameter_sender.py)."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def _spin_for(spinner: HotPathSpinner, seconds: float) -> None:
    import time

    end = time.monotonic() + seconds
    while time.monotonic() < end:
        spinner.spin_once(timeout_s=0.02)

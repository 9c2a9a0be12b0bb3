"""The one episode runner: every batch of episodes (sweeps, posture search, gain search, ``tfs fit``)
goes through ``run_batch`` / ``Runner``.

Backends:

- ``local`` (default): a fork pool of ``workers`` processes on this machine (in this process for
  one worker, or one job);
- ``ray``: Ray tasks, one CPU each, on the cluster at ``address`` (``ray start --head`` on the
  head node, ``ray start --address HEAD:6379`` on the others; ``--address HEAD:6379`` or
  ``auto`` here), or, without an address, on a local Ray instance of ``workers`` CPUs.

Results come back in job order on both backends. A job is a plain picklable value that carries
everything its function needs, seeds included, and the function is a module-level one that
reads no global random state: so a batch gives the same results on either backend and for any
number of workers. ``initializer(*initargs)`` runs once per worker process before its first job
(the gain search loads its robot and patterns there), as ``multiprocessing.Pool`` does.

Network and priority: a local Ray instance is kept on loopback
(``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0`` makes Ray use 127.0.0.1 as the node address, its
default on macOS and Windows), Ray's usage statistics are off (``RAY_USAGE_STATS_ENABLED=0``):
no packet leaves the machine; its workers run at nice 0 like the local pool's (Ray's default
is 15). Every worker runs with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` unless its
environment says otherwise.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import multiprocessing
import os
import socket
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.rosenv import ensure_local_dds

J = TypeVar("J")
R = TypeVar("R")

BACKENDS = ("local", "ray")
WORKERS = 2  # the machine has 2 cores, and is shared
RAY_PIN = "ray==2.61.0"  # requirements.txt

OnResult = Callable[[int, Any], None]  # (job index, its result), in completion order

_INITIALISED: set[str] = set()  # initializer keys run in this (worker) process
_RAY_STARTED_BY_US = False


def add_runner_options(parser: argparse.ArgumentParser, workers: bool = False) -> None:
    """``--backend local|ray`` and ``--address ADDR`` (and ``--workers N`` if asked)."""
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="where episodes run: local worker processes (default) or a Ray cluster")
    parser.add_argument("--address", default=None, metavar="ADDR",
                        help="ray: the cluster's head, HOST:PORT or 'auto' (default: a local Ray instance)")
    if workers:
        parser.add_argument("--workers", type=int, default=WORKERS,
                            help=f"local worker processes, or the local Ray instance's CPUs (default {WORKERS})")


def check_runner_args(backend: str, workers: int, address: str | None) -> None:
    """One-line errors (ConfigError, exit 2) for a bad combination."""
    if backend not in BACKENDS:
        raise ConfigError("--backend", "value", f"must be one of {', '.join(BACKENDS)}, got {backend!r}")
    if workers < 1:
        raise ConfigError("--workers", "value", f"must be >= 1, got {workers}")
    if address is not None and backend != "ray":
        raise ConfigError("--address", "value", "only with --backend ray")


def _run_job(fn: Callable[[Any], Any], key: str | None, initializer: Callable[..., None] | None,
             initargs: tuple[Any, ...], indexed: tuple[int, Any]) -> tuple[int, Any]:
    """In a worker: the initializer once per process, then ``fn(job)``, tagged with its index."""
    ensure_local_dds()
    if initializer is not None and key is not None and key not in _INITIALISED:
        initializer(*initargs)
        _INITIALISED.add(key)
    i, job = indexed
    return i, fn(job)


def _importable(fn: Any) -> Any:
    """``fn`` as its module's attribute when it was defined in a module run with ``python -m``:
    Ray pickles ``__main__`` functions by value, each with a copy of the globals it reads, so an
    initializer's context would never reach the job function (the gain search's ``_CTX``). By
    module name, the worker imports the module and both share its globals."""
    if fn is None or getattr(fn, "__module__", None) != "__main__":
        return fn
    spec = getattr(sys.modules["__main__"], "__spec__", None)
    if spec is None or not spec.name or spec.name == "__main__":
        return fn
    return getattr(importlib.import_module(spec.name), fn.__qualname__, fn)


def _ray() -> Any:
    try:
        import ray
    except ImportError as err:
        raise ConfigError("--backend", "ray", f"ray is not installed in this environment ({RAY_PIN})") from err
    return ray


PROBE_TIMEOUT_S = 5.0


def probe_address(address: str) -> None:
    """A one-line error (ConfigError) unless ``HOST:PORT`` accepts a TCP connection: Ray itself
    retries an unreachable head for minutes, logging every attempt. ``auto`` and ``ray://``
    addresses are left to Ray."""
    if address == "auto" or "://" in address:
        return
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        raise ConfigError("--address", address, "expected HOST:PORT (the head's `ray start --head --port`) or auto")
    try:
        socket.create_connection((host, int(port)), timeout=PROBE_TIMEOUT_S).close()
    except OSError as err:
        raise ConfigError("--address", address, f"no Ray head answers there ({err.strerror or err})") from err


def ray_init(address: str | None, workers: int) -> float:
    """Connect to the cluster at ``address`` or start a local instance of ``workers`` CPUs, once per
    process; the seconds it took (0 when already connected)."""
    global _RAY_STARTED_BY_US
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    if address is None:  # read by ray at import: must precede it
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
        # Ray runs its workers at nice 15 by default; on a shared machine they then get half the CPU
        # the local pool's workers get. The same priority as the local backend's:
        os.environ.setdefault("RAY_worker_niceness", "0")
    ensure_local_dds()  # workers of a local instance inherit this process's environment
    ray = _ray()
    if ray.is_initialized():
        return 0.0
    if address is not None:
        probe_address(address)
    start = time.perf_counter()
    try:
        if address is None:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False, logging_level="warning")
            _RAY_STARTED_BY_US = True
        else:
            ray.init(address=address, log_to_driver=False, logging_level="warning")
    except (ConnectionError, RuntimeError, ValueError) as err:
        where = address if address is not None else "a local instance"
        raise ConfigError("--address", str(where), f"cannot start Ray: {str(err).splitlines()[0]}") from err
    took = time.perf_counter() - start
    what = f"connected to {address}" if address is not None else f"started a local instance of {workers} CPUs"
    print(f"ray: {what} in {took:.1f} s", file=sys.stderr, flush=True)
    return took


def ray_shutdown() -> None:
    """Stop the local Ray instance this process started (a cluster is left running)."""
    global _RAY_STARTED_BY_US
    if _RAY_STARTED_BY_US:
        _ray().shutdown()
        _RAY_STARTED_BY_US = False


class Runner:
    """A worker pool kept across batches (the gain search maps once per generation).

    ``with Runner(...) as pool: results = pool.map(fn, jobs)``. The local backend forks its
    processes on first use; the Ray backend connects (or starts a local instance) on first use
    and stays connected for the process's life (``ray_shutdown`` stops it).
    """

    def __init__(self, backend: str = "local", workers: int = WORKERS, address: str | None = None,
                 initializer: Callable[..., None] | None = None, initargs: tuple[Any, ...] = ()) -> None:
        check_runner_args(backend, workers, address)
        self.backend = backend
        self.workers = workers
        self.address = address
        self.initializer = initializer
        self.initargs = initargs
        self._key = f"{os.getpid()}-{id(self)}-{time.monotonic_ns()}" if initializer is not None else None
        self._pool: Any = None
        self._ray_task: Any = None
        self._ray_initargs: Any = None
        self.ray_init_s = 0.0

    def __enter__(self) -> Runner:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool.join()
            self._pool = None

    def map(self, fn: Callable[[J], R], jobs: Sequence[J], on_result: OnResult | None = None) -> list[R]:
        """``[fn(job) for job in jobs]`` on the backend, in job order; ``on_result(i, r)`` as each
        one finishes (in the parent process)."""
        jobs = list(jobs)
        if not jobs:
            return []
        if self.backend == "ray":
            return self._map_ray(fn, jobs, on_result)
        return self._map_local(fn, jobs, on_result)

    def _map_local(self, fn: Callable[[J], R], jobs: list[J], on_result: OnResult | None) -> list[R]:
        out: dict[int, Any] = {}
        call = functools.partial(_run_job, fn, self._key, self.initializer, self.initargs)
        if self.workers <= 1 or (len(jobs) == 1 and self._pool is None):
            results: Any = map(call, enumerate(jobs))
        else:
            if self._pool is None:
                self._pool = multiprocessing.get_context("fork").Pool(self.workers)
            results = self._pool.imap_unordered(call, enumerate(jobs))
        for i, r in results:
            out[i] = r
            if on_result is not None:
                on_result(i, r)
        return [out[i] for i in range(len(jobs))]

    def _map_ray(self, fn: Callable[[J], R], jobs: list[J], on_result: OnResult | None) -> list[R]:
        self.ray_init_s += ray_init(self.address, self.workers)  # before ray is imported: it sets its env
        ray = _ray()
        if self._ray_task is None:
            self._ray_task = ray.remote(num_cpus=1, max_retries=0)(_run_job)
            self._ray_initargs = ray.put(self.initargs)
        fn_ref = ray.put(_importable(fn))
        init = _importable(self.initializer)
        pending = {self._ray_task.remote(fn_ref, self._key, init, self._ray_initargs, (i, job))
                   for i, job in enumerate(jobs)}
        out: dict[int, Any] = {}
        while pending:
            ready, rest = ray.wait(list(pending), num_returns=1)
            pending = set(rest)
            for ref in ready:
                try:
                    i, r = ray.get(ref)
                except ray.exceptions.RayTaskError as err:
                    raise err.as_instanceof_cause() from None
                out[i] = r
                if on_result is not None:
                    on_result(i, r)
        return [out[i] for i in range(len(jobs))]


def run_batch(fn: Callable[[J], R], jobs: Sequence[J], backend: str = "local", workers: int = WORKERS,
              address: str | None = None, on_result: OnResult | None = None) -> list[R]:
    """``[fn(job) for job in jobs]`` on ``backend`` (module docstring), in job order."""
    with Runner(backend, workers, address) as pool:
        return pool.map(fn, jobs, on_result)

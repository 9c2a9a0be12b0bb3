"""Test-run environment: DDS on loopback only, and ROS domains of this run's own.

The run gets a domain at start (unit tests in src/ use it). Each graph-test module under tests/
(in tests/test_faults.py each test, ``ROS_DOMAIN_PER_TEST``) gets a fresh one: a SIGKILLed node
leaves its Fast DDS shared-memory ports behind, named by domain and participant index, and a port
whose owner died mid-operation has stalled the next participants of that domain (a node that never
discovered the graph, one that hung sending to it). Every domain is held by a lock file, so two
test runs on this machine never share one. ``TFS_TEST_DOMAIN_ID`` pins one domain for everything.
"""

from __future__ import annotations

import fcntl
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

import pytest

DOMAINS = range(1, 101)  # every port of 1..100 stays below Linux's ephemeral range
LOCK_DIR = Path(tempfile.gettempdir()) / "tfs_ros_domains"
_next = [os.getpid()]  # where the search for a free domain starts: runs start apart


def _take_domain() -> tuple[int, IO[str]]:
    """The next domain no other test run holds, and its lock (held until the file is closed)."""
    LOCK_DIR.mkdir(exist_ok=True)
    for _ in DOMAINS:
        domain = DOMAINS[_next[0] % len(DOMAINS)]
        _next[0] += 1
        lock = (LOCK_DIR / f"{domain}.lock").open("w")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.close()
            continue
        return domain, lock
    raise RuntimeError(f"every ROS domain in {DOMAINS} is held by another test run (locks in {LOCK_DIR})")


# Set before any test imports rclpy or starts a node process (they inherit it).
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
PINNED = "TFS_TEST_DOMAIN_ID" in os.environ
if PINNED:
    os.environ["ROS_DOMAIN_ID"] = os.environ["TFS_TEST_DOMAIN_ID"]
else:
    _run_domain, _run_lock = _take_domain()
    os.environ["ROS_DOMAIN_ID"] = str(_run_domain)


def _own_domain() -> Iterator[None]:
    if PINNED:
        yield
        return
    before = os.environ["ROS_DOMAIN_ID"]
    domain, lock = _take_domain()
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    try:
        yield
    finally:
        os.environ["ROS_DOMAIN_ID"] = before
        lock.close()


def _is_graph_test(request: pytest.FixtureRequest) -> bool:
    return Path(str(request.path)).parent.name == "tests"


@pytest.fixture(scope="module", autouse=True)
def ros_domain_per_module(request: pytest.FixtureRequest) -> Iterator[None]:
    """Autouse, so it runs before the module's own fixtures (some start nodes)."""
    if _is_graph_test(request) and not getattr(request.module, "ROS_DOMAIN_PER_TEST", False):
        yield from _own_domain()
    else:
        yield


@pytest.fixture(autouse=True)
def ros_domain_per_test(request: pytest.FixtureRequest) -> Iterator[None]:
    if _is_graph_test(request) and getattr(request.module, "ROS_DOMAIN_PER_TEST", False):
        yield from _own_domain()
    else:
        yield

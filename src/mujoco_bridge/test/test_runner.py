"""The episode runner's local backend and the progress reporter (the Ray backend: tests/test_runner_cli.py)."""

from __future__ import annotations

import io
import os
import time

import pytest

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.progress import Progress, format_duration
from mujoco_bridge.runner import Runner, check_runner_args, run_batch

_CALLS: dict[str, int] = {}


def _square_after(job: tuple[int, float]) -> int:
    value, sleep_s = job
    time.sleep(sleep_s)
    return value * value


def _pid(_job: object) -> int:
    return os.getpid()


def _count_init(name: str) -> None:
    _CALLS[name] = _CALLS.get(name, 0) + 1


def _inits_seen(_job: object) -> tuple[int, int]:
    return os.getpid(), _CALLS.get("ctx", 0)


def _discovery(_job: object) -> str | None:
    return os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE")


def _fail(job: int) -> int:
    if job == 2:
        raise ValueError("job 2 is bad")
    return job


def test_results_come_back_in_job_order_whatever_finishes_first() -> None:
    jobs = [(1, 1.5), (2, 0.0), (3, 0.2), (4, 0.0), (5, 0.0)]  # the first job finishes last
    seen: list[tuple[int, int]] = []
    out = run_batch(_square_after, jobs, workers=2, on_result=lambda i, r: seen.append((i, r)))
    assert out == [1, 4, 9, 16, 25]
    assert sorted(seen) == [(0, 1), (1, 4), (2, 9), (3, 16), (4, 25)]
    assert seen[-1] == (0, 1)  # reported as they finish, not in job order


def test_one_worker_runs_in_this_process_two_in_forked_ones() -> None:
    assert set(run_batch(_pid, range(3), workers=1)) == {os.getpid()}
    pids = set(run_batch(_pid, range(6), workers=2))
    assert os.getpid() not in pids and 1 <= len(pids) <= 2
    assert run_batch(_pid, [], workers=2) == []


def test_initializer_runs_once_per_worker_process_across_batches() -> None:
    with Runner("local", 2, initializer=_count_init, initargs=("ctx",)) as pool:
        rows = pool.map(_inits_seen, range(8)) + pool.map(_inits_seen, range(8))
    assert {n for _, n in rows} == {1}  # every job saw its process initialised exactly once
    assert _CALLS.get("ctx", 0) == 0  # ... in the workers, not here


def test_workers_keep_dds_on_loopback(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_AUTOMATIC_DISCOVERY_RANGE", raising=False)
    assert set(run_batch(_discovery, range(2), workers=2)) == {"LOCALHOST"}


def test_a_failing_job_raises_its_own_error() -> None:
    with pytest.raises(ValueError, match="job 2 is bad"):
        run_batch(_fail, range(4), workers=2)


@pytest.mark.parametrize(("backend", "workers", "address", "option"), [
    ("dask", 2, None, "--backend"), ("local", 0, None, "--workers"), ("local", 2, "h:6379", "--address")])
def test_bad_runner_options_are_config_errors(backend: str, workers: int, address: str | None, option: str) -> None:
    with pytest.raises(ConfigError, match=option):
        check_runner_args(backend, workers, address)


def test_plain_progress_lines_show_done_total_time_left_and_best() -> None:
    out = io.StringIO()
    bar = Progress(3, "sweep v0", stream=out, terminal=False)
    bar.set_best("converging [0.5, 0.8]")
    bar.update()
    time.sleep(0.01)
    bar.update()  # within PLAIN_MIN_INTERVAL_S of the first: no line
    bar.update()  # the last one: always a line
    lines = out.getvalue().splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("sweep v0: 1/3 episodes, ") and " left; converging [0.5, 0.8]" in lines[0]
    assert lines[1].startswith("sweep v0: 3/3 episodes, ") and "left" not in lines[1]


def test_progress_bar_on_a_terminal_stream() -> None:
    out = io.StringIO()
    with Progress(4, "posture", stream=out, terminal=True) as bar:
        for _ in range(4):
            bar.set_best("2 cells walk")
            bar.update()
    text = out.getvalue()
    assert "posture" in text and "4/4" in text and "2 cells walk" in text and "\r" in text


def test_durations_read_as_a_person_reads_them() -> None:
    assert [format_duration(s) for s in (4.4, 65, 3725)] == ["4s", "1m05s", "1h02m"]

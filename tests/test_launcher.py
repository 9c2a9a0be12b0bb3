"""tfs launch: signals are forwarded and the graph shuts down cleanly; a dying node fails the launch."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

from graph_harness import launch, stop


def _launch(bag: Path, log: Path) -> subprocess.Popen[bytes]:
    return launch("stand", "--duration", "600", "--bag", str(bag), log=log)


def _wait_for(log: Path, text: str, timeout_s: float = 60.0) -> None:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if text in log.read_text(errors="replace"):
            return
        time.sleep(0.2)
    raise AssertionError(f"{text!r} not seen:\n{log.read_text()[-3000:]}")


def _children(launcher_pid: int) -> dict[str, int]:
    """The launcher's node processes, by executable name."""
    out = subprocess.run(["ps", "-ww", "-o", "pid=,args=", "--ppid", str(launcher_pid)],  # -ww: no width cut
                         capture_output=True, text=True)
    pids = {}
    for line in out.stdout.splitlines():
        pid, args = line.strip().split(maxsplit=1)
        for exe in ("recorder", "mujoco_bridge", "tfs_controller"):
            if f"/{exe} --ros-args" in args:
                pids[exe] = int(pid)
    return pids


def test_sigint_stops_every_node_and_the_bag_is_closed(tmp_path: Path) -> None:
    bag, log = tmp_path / "bag", tmp_path / "launch.log"
    proc = _launch(bag, log)
    try:
        _wait_for(log, "lockstep at")
        time.sleep(3.0)
        proc.send_signal(signal.SIGINT)
        code = proc.wait(timeout=30)
    finally:
        stop(proc)
    text = log.read_text()
    assert code == 130, text[-2000:]
    assert "died" not in text
    assert (bag / "metadata.yaml").is_file(), "the recorder closed the bag"
    assert "[recorder] bag closed" in text


def test_a_node_that_dies_fails_the_launch(tmp_path: Path) -> None:
    bag, log = tmp_path / "bag", tmp_path / "launch.log"
    proc = _launch(bag, log)
    try:
        _wait_for(log, "lockstep at")
        pids = _children(proc.pid)
        assert "tfs_controller" in pids, pids
        os.kill(pids["tfs_controller"], signal.SIGKILL)
        code = proc.wait(timeout=30)
    finally:
        stop(proc)
    text = log.read_text()
    assert code == 1, text[-2000:]
    assert "tfs_controller died" in text
    assert (bag / "metadata.yaml").is_file(), "the others were stopped cleanly"

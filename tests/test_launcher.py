"""tfs launch: signals are forwarded and the graph shuts down cleanly; a dying node fails the launch."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

from graph_harness import launch, node_pids, stop, wait_for_text


def _launch(bag: Path, log: Path) -> subprocess.Popen[bytes]:
    return launch("stand", "--duration", "600", "--bag", str(bag), log=log)


def test_sigint_stops_every_node_and_the_bag_is_closed(tmp_path: Path) -> None:
    bag, log = tmp_path / "bag", tmp_path / "launch.log"
    proc = _launch(bag, log)
    try:
        wait_for_text(log, "lockstep at")
        time.sleep(3.0)
        proc.send_signal(signal.SIGINT)
        code = proc.wait(timeout=30)
    finally:
        stop(proc)
    text = log.read_text()
    assert code == 130, text[-2000:]
    assert "died" not in text
    assert (bag / "metadata.yaml").is_file(), "the recorder closed the bag"
    assert "[mujoco_bridge] bag closed" in text  # the recorder runs in the bridge's process


def test_a_node_that_dies_fails_the_launch(tmp_path: Path) -> None:
    bag, log = tmp_path / "bag", tmp_path / "launch.log"
    proc = _launch(bag, log)
    try:
        wait_for_text(log, "lockstep at")
        pids = node_pids(proc.pid)
        assert "tfs_controller" in pids, pids
        os.kill(pids["tfs_controller"], signal.SIGKILL)
        code = proc.wait(timeout=30)
    finally:
        stop(proc)
    text = log.read_text()
    assert code == 1, text[-2000:]
    assert "tfs_controller died" in text
    assert (bag / "metadata.yaml").is_file(), "the others were stopped cleanly"

"""Starting the project's graphs from tests, as separate processes."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def node_process(executable: str, *params: str, log: Path) -> subprocess.Popen[bytes]:
    """One node with ``-p name:=value`` parameters, its output in ``log``."""
    args = [str(BIN / executable), "--ros-args"]
    for p in params:
        args += ["-p", p]
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.Popen(args, stdout=log.open("wb"), stderr=subprocess.STDOUT, env=env, cwd=REPO)


def stop(proc: subprocess.Popen[bytes], timeout_s: float = 15.0) -> int:
    """SIGINT (a launcher stops its nodes and closes the bag), then SIGKILL after ``timeout_s``."""
    if proc.poll() is None:
        proc.send_signal(2)
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode


def launch(*args: str, log: Path) -> subprocess.Popen[bytes]:
    """``tfs launch ARGS`` in the background, output in ``log``."""
    return subprocess.Popen([str(BIN / "tfs"), "launch", *args], stdout=log.open("wb"), stderr=subprocess.STDOUT,
                            cwd=REPO, env=dict(os.environ))


def wait_until(condition: Callable[[], bool], timeout_s: float, spin: Callable[[], None]) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        spin()
        if condition():
            return True
    return False


def tfs(*args: str, timeout_s: float = 60.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(BIN / "tfs"), *args], capture_output=True, text=True, timeout=timeout_s, cwd=REPO)


def wait_for_text(log: Path, text: str, timeout_s: float = 60.0) -> None:
    """Until ``text`` appears in ``log`` (AssertionError with the log's tail after ``timeout_s``)."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if text in log.read_text(errors="replace"):
            return
        time.sleep(0.2)
    raise AssertionError(f"{text!r} not seen:\n{log.read_text(errors='replace')[-3000:]}")


def node_pids(launcher_pid: int) -> dict[str, int]:
    """The launcher's node processes, by executable name."""
    out = subprocess.run(["ps", "-ww", "-o", "pid=,args=", "--ppid", str(launcher_pid)],  # -ww: no width cut
                         capture_output=True, text=True)
    pids = {}
    for line in out.stdout.splitlines():
        pid, args = line.strip().split(maxsplit=1)
        exe = args.split(" --ros-args")[0].rsplit("/", 1)[-1] if " --ros-args" in args else None
        if exe and exe.startswith("tfs_composed "):  # several nodes in one process: each name maps to it
            words = args.split()
            for i, word in enumerate(words[:-1]):
                if word == "--node":
                    pids[words[i + 1]] = int(pid)
        elif exe:
            pids[exe] = int(pid)
    return pids


def last_diagnostics(bag: Path, prefix: str) -> dict[str, str]:
    """The key-values of the last /diagnostics status in ``bag`` whose name starts with ``prefix``."""
    from mujoco_bridge.bag.reader import open_messages

    last: dict[str, str] = {}
    for *_, msg in open_messages(bag, ["/diagnostics"]):
        for status in msg.status:  # type: ignore[attr-defined]
            if status.name.startswith(prefix):
                last = {kv.key: kv.value for kv in status.values}
    return last

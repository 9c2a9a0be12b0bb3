"""Starts a graph as separate processes and shuts it down cleanly.

Like ``ros2 launch``: one process per node from its entry point, output
prefixed with the node name, SIGINT/SIGTERM forwarded. A run ends when the bridge
finishes its duration (exit 0), or when any node marked ``on_exit: shutdown`` exits
(a failure if its exit code is not 0): the others are then asked to stop with SIGINT, so
the recorder closes its bag. A node without it (the pattern generator, the supervisor) may
die and the run goes on without it, reported at once and in a non-zero exit at the end.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import TextIO

from mujoco_bridge.core.launch_description import NodeLaunch
from mujoco_bridge.rosenv import ensure_local_dds

STOP_GRACE_S = 10.0


def _die_with_parent() -> None:
    """In the child, before exec: SIGTERM when the launcher dies, however it dies (Linux).

    A launcher killed with SIGKILL cannot forward anything; without this its nodes
    would live on, orphaned, and keep talking on the same ROS domain."""
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass  # not Linux: the launcher's own signal forwarding still applies


def find_executable(name: str) -> str:
    """Entry points live beside this interpreter (venv) or, after colcon, on PATH/lib."""
    here = Path(sys.executable).parent / name
    if here.exists():
        return str(here)
    found = shutil.which(name)
    if found is None:
        raise FileNotFoundError(f"executable {name!r} not found beside {sys.executable} or on PATH")
    return found


@dataclass
class RunningNode:
    spec: NodeLaunch
    process: subprocess.Popen[str]
    lines: list[str] = field(default_factory=list)


@dataclass
class LaunchResult:
    exit_code: int
    returncodes: dict[str, int | None]
    lines: dict[str, list[str]]
    wall_time_s: float


class Launcher:
    def __init__(self, nodes: Sequence[NodeLaunch], *, end_node: str = "mujoco_bridge",
                 echo: TextIO | None = sys.stdout, env: dict[str, str] | None = None,
                 monitor: Callable[[Launcher], None] | None = None) -> None:
        """``monitor(launcher)`` runs in a thread of its own once every node has started (a soak
        samples the nodes' memory there); it reads ``running`` and ``done``."""
        self.specs = list(nodes)
        self.end_node = end_node
        self.echo = echo
        self.env = dict(os.environ if env is None else env)
        ensure_local_dds(self.env)
        self.env.setdefault("PYTHONUNBUFFERED", "1")
        self.env.setdefault("PYTHONFAULTHANDLER", "1")  # a node's crash in native code logs its Python stack
        self.running: list[RunningNode] = []
        self.gone: list[RunningNode] = []  # nodes without on_exit: shutdown that ended mid-run
        self._stop_requested = False
        self._echo_lock = threading.Lock()
        self.monitor = monitor
        self.done = threading.Event()  # set when the run is over and every node stopped

    def _pump(self, node: RunningNode) -> None:
        assert node.process.stdout is not None
        for line in node.process.stdout:
            line = line.rstrip("\n")
            node.lines.append(line)
            if self.echo is not None:
                with self._echo_lock:
                    print(f"[{node.spec.name}] {line}", file=self.echo, flush=True)

    def start(self) -> None:
        for spec in self.specs:
            cmd = [find_executable(spec.executable), *spec.ros_args()]
            proc = subprocess.Popen(
                cmd, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                start_new_session=True,  # our own signal forwarding, not the terminal's
                preexec_fn=_die_with_parent,
            )
            node = RunningNode(spec, proc)
            threading.Thread(target=self._pump, args=(node,), daemon=True).start()
            self.running.append(node)

    def request_stop(self, signum: int = signal.SIGINT, _frame: FrameType | None = None) -> None:
        self._stop_requested = True

    def run(self, timeout_s: float | None = None) -> LaunchResult:
        """Start everything, wait for the end node or a failure, then stop the rest."""
        t0 = time.monotonic()
        previous = {s: signal.signal(s, self.request_stop) for s in (signal.SIGINT, signal.SIGTERM)}
        failed = False
        try:
            self.start()
            if self.monitor is not None:
                threading.Thread(target=self.monitor, args=(self,), daemon=True).start()
            while not self._stop_requested:
                if timeout_s is not None and time.monotonic() - t0 > timeout_s:
                    self._say(f"timed out after {timeout_s:.0f} s")
                    failed = True
                    break
                done = [n for n in self.running if n.process.poll() is not None and n not in self.gone]
                for n in done:
                    code = n.process.returncode
                    if n.spec.on_exit == "shutdown" or n.spec.name == self.end_node:
                        continue
                    self.gone.append(n)
                    what = "exited" if code == 0 else f"died with exit code {code}"
                    self._say(f"{n.spec.name} {what} after {time.monotonic() - t0:.1f} s; the run goes on "
                              "without it (not on_exit: shutdown)")
                critical = [n for n in done if n not in self.gone]
                if any(n.process.returncode != 0 for n in critical):
                    for n in critical:
                        if n.process.returncode != 0:
                            self._say(f"{n.spec.name} died with exit code {n.process.returncode}")
                    failed = True
                    break
                if any(n.spec.name == self.end_node for n in critical):
                    break
                if critical:
                    self._say(f"{critical[0].spec.name} exited before the run ended")
                    failed = True
                    break
                time.sleep(0.05)
            self.stop()
        finally:
            self.done.set()
            for s, handler in previous.items():
                signal.signal(s, handler)
        codes = {n.spec.name: n.process.returncode for n in self.running}
        bad_exit = any(c not in (0, -signal.SIGINT) for c in codes.values())
        return LaunchResult(
            exit_code=1 if (failed or bad_exit) else (130 if self._stop_requested else 0),
            returncodes=codes,
            lines={n.spec.name: n.lines for n in self.running},
            wall_time_s=time.monotonic() - t0,
        )

    def stop(self) -> None:
        """SIGINT to every node still running (last started first), then SIGKILL after a grace."""
        alive = [n for n in reversed(self.running) if n.process.poll() is None]
        for n in alive:
            n.process.send_signal(signal.SIGINT)
        deadline = time.monotonic() + STOP_GRACE_S
        for n in alive:
            try:
                n.process.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                self._say(f"{n.spec.name} ignored SIGINT for {STOP_GRACE_S:.0f} s; killing it")
                n.process.kill()
                n.process.wait()

    def _say(self, text: str) -> None:
        if self.echo is not None:
            with self._echo_lock:
                print(f"[launch] {text}", file=self.echo, flush=True)

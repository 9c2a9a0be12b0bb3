"""The episode runner through the entry points: the same results on a local Ray instance as on the
local pool, progress under a terminal and off it, one pool in the code (issue 18)."""

from __future__ import annotations

import errno
import fcntl
import json
import os
import pty
import struct
import subprocess
import termios
import time
from pathlib import Path

import pytest
from graph_harness import BIN, REPO, tfs

SWEEP = ("sweep", "v0", "--from", "0.6", "--to", "1.0", "--step", "0.2", "--duration", "5")


@pytest.mark.timeout(600)
def test_sweep_v0_gives_the_same_json_on_ray_and_locally(tmp_path: Path) -> None:
    local = tfs(*SWEEP, "--json", str(tmp_path / "local.json"), timeout_s=300)
    assert local.returncode == 0, local.stderr[-2000:]
    ray = tfs(*SWEEP, "--backend", "ray", "--json", str(tmp_path / "ray.json"), timeout_s=300)
    assert ray.returncode == 0, ray.stderr[-2000:]
    assert "ray: started a local instance of 2 CPUs in" in ray.stderr
    doc = json.loads((tmp_path / "ray.json").read_text())
    assert [r["v0_mps"] for r in doc["results"]] == [0.6, 0.8, 1.0] and doc["results"][0]["steps"] > 0
    assert (tmp_path / "ray.json").read_bytes() == (tmp_path / "local.json").read_bytes()
    assert ray.stdout.replace("ray.json", "local.json").replace("ray.png", "local.png") == local.stdout


@pytest.mark.timeout(600)
def test_gain_search_scores_the_same_candidates_on_ray_and_locally(tmp_path: Path) -> None:
    """The gain search's pool has an initializer (robot and patterns loaded once per worker)."""
    def search(backend: str) -> tuple[str, str]:
        out = tmp_path / f"{backend}.yaml"
        run = subprocess.run([str(BIN / "python"), "-m", "tfs_controller.gain_search", "--v0", "0.8", "--duration",
                              "1.5", "--generations", "2", "--population", "2", "--seed", "3", "--backend", backend,
                              "--out", str(out)], capture_output=True, text=True, timeout=300, cwd=REPO)
        assert run.returncode == 0, run.stderr[-2000:]
        return out.read_text(), "\n".join(line for line in run.stdout.splitlines() if line.startswith("gen "))

    local, ray = search("local"), search("ray")
    assert local == ray
    assert len(local[1].splitlines()) == 2  # both generations ran, their scores agreeing line by line


def _on_a_terminal(args: list[str], timeout_s: float) -> tuple[int, str]:
    """Run ``args`` with stdin, stdout and stderr on a pseudo-terminal 120 columns wide."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 120, 0, 0))
    proc = subprocess.Popen(args, stdin=slave, stdout=slave, stderr=slave, cwd=REPO, close_fds=True)
    os.close(slave)
    chunks: list[bytes] = []
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            data = os.read(master, 65536)
        except OSError as err:  # EIO: the child closed the terminal
            if err.errno != errno.EIO:
                raise
            break
        if not data:
            break
        chunks.append(data)
    os.close(master)
    return proc.wait(timeout=60), b"".join(chunks).decode(errors="replace")


def test_sweep_shows_a_progress_bar_on_a_terminal(tmp_path: Path) -> None:
    status, text = _on_a_terminal([str(BIN / "tfs"), *SWEEP, "--json", str(tmp_path / "s.json")], 300)
    assert status == 0, text[-2000:]
    assert "\r" in text and "sweep v0:" in text
    assert "3/3" in text and "100%" in text and "converging" in text  # done/total, and the best so far
    assert "episode/s" in text or "s/episode" in text  # tqdm's rate, next to the time left
    assert "converging range:" in text and "json:" in text  # the command's own lines, kept


def test_sweep_prints_plain_progress_lines_off_a_terminal(tmp_path: Path) -> None:
    run = tfs(*SWEEP, "--json", str(tmp_path / "s.json"), timeout_s=300)
    assert run.returncode == 0, run.stderr[-2000:]
    lines = [line for line in run.stderr.splitlines() if line.startswith("sweep v0: ")]
    assert lines and lines[-1].startswith("sweep v0: 3/3 episodes") and "\r" not in run.stderr
    assert run.stdout.splitlines()[-3].startswith("converging range:")


def test_bad_runner_options_are_one_line_errors(tmp_path: Path) -> None:
    for cmd in (["sweep", "v0", "--from", "0.6", "--to", "0.8", "--step", "0.2", "--json", str(tmp_path / "s.json")],
                ["posture", "x_sym", "--slope", "2"]):
        run = tfs(*cmd, "--address", "127.0.0.1:6379")
        assert run.returncode == 2 and run.stderr.count("\n") == 1 and "--address" in run.stderr, run.stderr
    for address, why in (("127.0.0.1:1", "no Ray head answers there"), ("nonsense", "expected HOST:PORT")):
        run = tfs(*SWEEP, "--backend", "ray", "--address", address, "--json", str(tmp_path / "s.json"))
        assert run.returncode == 2 and run.stderr.count("\n") == 1 and why in run.stderr, run.stderr
    run = tfs("fit", "nusbip", "--out", str(tmp_path / "fit"), "--workers", "0")
    assert run.returncode == 2 and "--workers" in run.stderr and "Traceback" not in run.stderr


def test_the_pool_code_exists_once() -> None:
    """Every batch of episodes goes through mujoco_bridge.runner: no other module makes a pool."""
    found = [str(p.relative_to(REPO)) for p in sorted((REPO / "src").rglob("*.py"))
             if "multiprocessing" in p.read_text(encoding="utf-8") or "ProcessPoolExecutor" in p.read_text()]
    assert found == ["src/mujoco_bridge/mujoco_bridge/runner.py"], found

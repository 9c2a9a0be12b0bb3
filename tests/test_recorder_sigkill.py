"""Graph-level test: real recorder processes, a 200 Hz sim-time publisher, SIGKILL, recover.

Every process gets a private ROS_DOMAIN_ID and LOCALHOST discovery: nothing leaves loopback.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import threading
import time
from datetime import UTC, datetime
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from mujoco_bridge.bag import bag_info, open_messages

ROOT = Path(__file__).resolve().parents[1]
BIN = ROOT / ".venv" / "bin"
# Private ids in 101..120 (the range this test owns), varied per run so two runs do not cross.
DOMAIN_PROCS = str(101 + 2 * (os.getpid() % 10))
DOMAIN_INPROC = str(int(DOMAIN_PROCS) + 1)
STEP = 5_000_000


def _env(domain: str) -> dict[str, str]:
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=domain, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1")
    return env


class _Proc:
    """A child process whose stdout lines are collected by a thread."""

    def __init__(self, args: list[str], cwd: Path) -> None:
        self.lines: list[str] = []
        self.popen = subprocess.Popen(
            args, cwd=cwd, env=_env(DOMAIN_PROCS), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
        )
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self) -> None:
        assert self.popen.stdout is not None
        for line in self.popen.stdout:
            self.lines.append(line.rstrip("\n"))

    def wait_line(self, prefix: str, timeout: float) -> str:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for line in list(self.lines):
                if line.startswith(prefix):
                    return line
            if self.popen.poll() is not None and not any(x.startswith(prefix) for x in self.lines):
                break
            time.sleep(0.02)
        raise AssertionError(f"no line {prefix!r} from {self.popen.args}; got {self.lines[-20:]}")

    def last_pub_ns(self) -> int:
        pubs = [int(x.split()[1]) for x in list(self.lines) if x.startswith("pub ")]
        return pubs[-1] if pubs else 0

    def stop(self) -> None:
        if self.popen.poll() is None:
            self.popen.kill()
        self.popen.wait(timeout=10)


def test_recorder_sigkill_then_recover(tmp_path: Path) -> None:
    killed, closed = tmp_path / "killed", tmp_path / "closed"
    rec_args = ["-p", "use_sim_time:=true", "-p", "flush_period_s:=0.5"]
    procs = [
        _Proc([str(BIN / "recorder"), "--ros-args", "-p", f"bag_dir:={killed}", *rec_args], tmp_path),
        _Proc(
            [
                str(BIN / "recorder"),
                "--ros-args",
                "-p",
                f"bag_dir:={closed}",
                "-p",
                "topics:=[/clock, /joint_states]",
                *rec_args,
            ],
            tmp_path,
        ),
    ]
    rec_kill, rec_term = procs
    try:
        for rec in procs:
            rec.wait_line("recording to ", 15)
        pub = _Proc([sys.executable, str(ROOT / "tests" / "_sim_publisher.py"), "4.0", "2"], tmp_path)
        procs.append(pub)
        pub.wait_line("start", 20)
        end = time.monotonic() + 15
        while pub.last_pub_ns() < 2_500_000_000:
            assert time.monotonic() < end and pub.popen.poll() is None, pub.lines[-5:]
            time.sleep(0.02)

        rec_kill.popen.send_signal(signal.SIGKILL)
        rec_kill.popen.wait(timeout=5)
        t_kill = pub.last_pub_ns()  # every stamp <= t_kill was published before the kill
        rec_term.popen.send_signal(signal.SIGTERM)
        assert rec_term.popen.wait(timeout=10) == 0
        rec_term.wait_line(f"bag closed: {closed}", 2)
    finally:
        for proc in procs:
            proc.stop()

    # Graceful stop: the bag is complete and holds only the requested topics.
    info = bag_info(closed)
    assert {t["name"] for t in info["topics"]} == {"/clock", "/joint_states"}

    # Killed: no metadata.yaml until recovered.
    assert not (killed / "metadata.yaml").exists()
    res = subprocess.run(
        [str(BIN / "tfs"), "bag", "recover", str(killed)], capture_output=True, text=True, timeout=60
    )
    assert res.returncode == 0, res.stderr
    assert "recovered" in res.stdout

    joints = [(ts, m) for _t, _ty, ts, m in open_messages(killed, topics=["/joint_states"])]
    stamps = [m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec for _ts, m in joints]  # type: ignore[attr-defined]
    assert stamps == [STEP * i for i in range(1, len(stamps) + 1)], "gap or reorder in recorded joint states"
    assert stamps[-1] >= t_kill - 1_000_000_000, (stamps[-1], t_kill)  # lost <= 1 s of sim time
    assert all(abs(ts - s) <= 100_000_000 for (ts, _m), s in zip(joints, stamps, strict=True))  # sim-time log
    clocks = list(open_messages(killed, topics=["/clock"]))
    assert len(clocks) >= len(stamps) - 2

    mcap_file = killed / "killed.mcap"
    with mcap_file.open("rb") as fh:
        decoded = make_reader(fh, decoder_factories=[DecoderFactory()]).iter_decoded_messages(
            ["/joint_states"]
        )
        mcap_stamps = [
            d.header.stamp.sec * 1_000_000_000 + d.header.stamp.nanosec for _s, _c, _m, d in decoded
        ]
    assert mcap_stamps == stamps
    assert (killed / "killed.mcap.damaged").exists()


def test_parameters_in_process(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """flush_period_s refuses out-of-range/NaN at runtime and keeps the old value."""
    monkeypatch.setenv("ROS_DOMAIN_ID", DOMAIN_INPROC)
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    import rclpy
    from rclpy.context import Context
    from rclpy.parameter import Parameter

    from mujoco_bridge.recorder_node import Recorder, default_bag_dir

    ctx = Context()
    rclpy.init(args=["--ros-args", "-p", f"bag_dir:={tmp_path / 'p'}"], context=ctx)
    try:
        node = Recorder(context=ctx)
        for bad in (math.nan, 0.0, 1.5, -0.1):
            (result,) = node.set_parameters([Parameter("flush_period_s", value=bad)])
            assert not result.successful and "(0, 1]" in result.reason
        assert node.get_parameter("flush_period_s").value == 0.5
        (result,) = node.set_parameters([Parameter("flush_period_s", value=0.2)])
        assert result.successful and node.writer is not None and node.writer.flush_period_ns == 200_000_000
        (result,) = node.set_parameters([Parameter("bag_dir", value="elsewhere")])
        assert not result.successful  # read-only
        assert node.close() == (tmp_path / "p").resolve()
        assert (tmp_path / "p" / "metadata.yaml").exists()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
    when = datetime(2026, 1, 2, 3, 4, 5, tzinfo=UTC)
    assert default_bag_dir("walk fast", when) == Path("bags/20260102T030405Z_walk_fast")

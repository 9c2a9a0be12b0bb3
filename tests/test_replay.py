"""Graph test: ``tfs replay`` into the project's recorder; the re-recorded bag analyses the same.

Private ROS_DOMAIN_ID in 141..160 (this test's range) and LOCALHOST discovery.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from mujoco_bridge.analysis.report import analyze
from mujoco_bridge.analysis.synthetic import ScriptedWalk, record_scripted_walk
from mujoco_bridge.bag import bag_info
from mujoco_bridge.core.robot import load_robot

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
DOMAIN = str(141 + os.getpid() % 20)
# `tfs replay` before main.py lists the command: the same register()/func path.
REPLAY = ("import argparse,sys; from mujoco_bridge.cli import replay_cmd; p=argparse.ArgumentParser();"
          "replay_cmd.register(p.add_subparsers()); a=p.parse_args(sys.argv[1:]); sys.exit(a.func(a))")


def _env() -> dict[str, str]:
    return dict(os.environ, ROS_DOMAIN_ID=DOMAIN, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1")


def test_replay_round_trip(tmp_path: Path) -> None:
    original = tmp_path / "original"
    record_scripted_walk(original, load_robot("nusbip"), ScriptedWalk(duration_s=1.6))
    copy = tmp_path / "replayed"
    rec = subprocess.Popen([str(BIN / "recorder"), "--ros-args", "-p", f"bag_dir:={copy}", "-p", "use_sim_time:=true"],
                           env=_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT)
    try:
        proc = subprocess.run([sys.executable, "-c", REPLAY, "replay", str(original), "--wait-for-subscribers", "1"],
                              env=_env(), capture_output=True, text=True, timeout=90, cwd=ROOT)
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout.startswith("replayed ")
        time.sleep(0.5)
    finally:
        rec.send_signal(2)
        out, _ = rec.communicate(timeout=20)
    assert rec.returncode == 0, out
    counts = {t["name"]: t["count"] for t in bag_info(copy)["topics"]}
    for t in bag_info(original)["topics"]:
        assert counts.get(t["name"]) == t["count"], t["name"]
    a, b = analyze(original).summary, analyze(copy).summary
    a.pop("bag"), b.pop("bag")
    # The replayed bag also holds the replaying node's own /rosout and /parameter_events.
    counts_a, counts_b = a.pop("message_counts"), b.pop("message_counts")
    assert all(counts_b[t] == n for t, n in counts_a.items())
    assert a == b
    assert a["touchdowns"] >= 2

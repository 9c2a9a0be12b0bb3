"""The soak's 3-minute version (``make soak`` runs 30): the walking graph recorded, every node's
memory flat, the bag complete and readable by both readers, the run analysable (#16)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from graph_harness import tfs


@pytest.mark.timeout(1200)
def test_three_minute_soak_passes(tmp_path: Path) -> None:
    run = tfs("soak", "--minutes", "3", "--sample-s", "20", "--out", str(tmp_path / "soak"), timeout_s=1100)
    report = json.loads((tmp_path / "soak" / "soak.json").read_text())
    # Late commands depend on the load beside the run (README Reliability: 0 in the quiet 30-minute
    # soak, several with a second test suite on the same cores), so they are reported, not asserted,
    # here; every other check must pass.
    print(f"soak: late commands {report['late_commands']}, failed checks {report['failed']}")
    assert set(report["failed"]) <= {"no_late_commands"}, (report["failed"], run.stdout[-3000:])
    assert run.returncode == (0 if not report["failed"] else 1)
    # (the recorder runs in the bridge's process: its memory is mujoco_bridge's)
    assert {"mujoco_bridge", "tfs_controller", "tfs_pattern_gen", "tfs_supervisor"} <= set(report["rss"])
    assert report["per_tick_min_share_pct"] >= 100.0
    assert report["readers"]["same_counts"] and report["readers"]["rosbags_messages"] > 180_000 * 4
    assert (tmp_path / "soak" / "soak_rss.png").stat().st_size > 10_000

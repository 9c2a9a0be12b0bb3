"""Changing the gait while the graph walks, through the standard parameter services."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from graph_harness import launch, stop, tfs

from mujoco_bridge.run_summary import bridge_report
from tfs_controller.gait_summary import load_gait_arrays, touchdowns


def test_omega_h_set_while_walking_shortens_the_steps_and_bad_values_are_refused(tmp_path: Path) -> None:
    bag, log = tmp_path / "bag", tmp_path / "launch.log"
    # Sim time runs 0.5-2x the wall clock here: room for the four tfs calls at either end of that.
    proc = launch("walk", "--duration", "60", "--bag", str(bag), log=log)
    try:
        end = time.monotonic() + 60
        while "tick 0: the graph is ready" not in log.read_text(errors="replace"):
            assert time.monotonic() < end and proc.poll() is None, log.read_text()[-3000:]
            time.sleep(0.2)
        time.sleep(3.0)  # two steps or more at the pattern's own omega_h (0.72 s each)
        ok = tfs("param", "set", "/tfs_pattern_gen", "omega_h", "4.8")
        assert ok.returncode == 0, ok.stderr
        for bad in ("nan", "40"):
            r = tfs("param", "set", "/tfs_pattern_gen", "omega_h", bad)
            assert r.returncode == 1 and "refused" in r.stderr and "omega_h_rad_s" in r.stderr, r.stderr
        assert tfs("param", "get", "/tfs_pattern_gen", "omega_h").stdout.strip() == "4.8"
        assert proc.wait(timeout=240) == 0, log.read_text()[-3000:]
    finally:
        stop(proc)
    a = load_gait_arrays(bag)
    idx, _ = touchdowns(a.t_s, a.switches)
    periods = np.diff(a.t_s[idx])
    assert len(periods) >= 12, periods
    # The first two steps are at the pattern's omega_h whatever the machine's speed; the last four at 4.8.
    assert np.median(periods[-4:]) < 0.95 * np.median(periods[:2]), periods  # pi/4.8 vs pi/4.36
    assert a.trunk_z_m[-1] > 0.5, "still walking upright at the end"
    # Each tfs param call is a new DDS participant the whole graph discovers, and a Python process
    # starting on a 2-core machine the graph's five share: at most one of the four may hold the
    # controller past the 100-ms deadline (CI saw one once). A late command re-sends the state; no
    # tick is lost.
    assert int(bridge_report(bag)["late_commands"]) <= 1

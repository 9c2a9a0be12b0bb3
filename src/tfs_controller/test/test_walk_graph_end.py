"""How long a graph walk ran, from the bridge's own lines, not from where the bag ends."""

from __future__ import annotations

from tfs_controller.cli.walk_cmd import bridge_ran_s

DONE = ("[mujoco_bridge] [INFO] [1.0] [mujoco_bridge]: done: 12.000 s simulated, real-time factor 0.748, "
        "late commands 0 (slowest round trip 2003.2 ms), rejected commands 0")


def test_a_bridge_that_ran_to_its_end_gives_its_sim_time() -> None:
    assert bridge_ran_s(["[mujoco_bridge] [INFO] [0.5] [mujoco_bridge]: tick 0: the graph is ready", DONE]) == 12.0


def test_a_fall_or_a_killed_bridge_gives_none() -> None:
    fell = ("[mujoco_bridge] [INFO] [1.0] [mujoco_bridge]: fell at 2.527 s: trunk pitch 0.81 rad; "
            "the run ends, as an in-process episode does")
    assert bridge_ran_s([fell, DONE.replace("12.000", "2.527")]) is None
    assert bridge_ran_s(["[mujoco_bridge] [INFO] [0.5] [mujoco_bridge]: tick 0: the graph is ready"]) is None
    assert bridge_ran_s([]) is None

"""Malformed messages on the topics /mujoco_bridge, /recorder and /scenario_player subscribe to (issue 16).

Hypothesis writes the contents; each message goes through CDR (rclpy.serialization)
to the node's own callback, in-process: the raw bytes for the recorder, which
subscribes raw. A malformed command or push is dropped and counted (on
/diagnostics) and the simulation goes on with the last valid efforts; the
recorder records whatever arrives and never dies of a clock reading.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
import rclpy
from fuzz_support import FUZZ, hostile_floats
from hypothesis import given
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from mujoco_bridge.bag.reader import bag_info
from mujoco_bridge.bridge_node import BridgeNode
from mujoco_bridge.core.pushes import MAX_PUSH_FORCE_N
from mujoco_bridge.core.robot import JOINT_NAMES
from mujoco_bridge.recorder_node import Recorder
from mujoco_bridge.ros_params import guard_sim_clock
from mujoco_bridge.scenario_player_node import ScenarioPlayer, parse_changes
from mujoco_bridge.state_msgs import CLOCK_QOS, to_time

INT32 = 2**31 - 1
UINT32 = 2**32 - 1


def wire(msg: Any) -> Any:
    return deserialize_message(serialize_message(msg), type(msg))


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Any]]:
    bag = tmp_path_factory.mktemp("fuzz_msgs") / "bag"
    # stop_on_fall off: random efforts topple the robot, and the bridge must go on stepping them.
    rclpy.init(args=["--ros-args", "-p", f"bag_dir:={bag}", "-p", "wait_for_node:=''", "-p", "use_sim_time:=true",
                     "-p", "stop_on_fall:=false"])
    bridge, recorder, player = BridgeNode(), Recorder(), ScenarioPlayer()
    player.pending = parse_changes("{changes: [{t_s: 1.0e+6, node: /tfs_pattern_gen, name: R_I, value: 0.9}]}")
    clock_guard = guard_sim_clock(bridge)  # as run_node does: every node runs with use_sim_time here
    bridge._started = True  # as after the start-up waits: tick 0 is out, commands are stepped on
    recorder._subscribe("/clock", ["rosgraph_msgs/msg/Clock"], [CLOCK_QOS])
    recorder._subscribe("/joint_commands", ["sensor_msgs/msg/JointState"], [CLOCK_QOS])
    try:
        yield {"bridge": bridge, "recorder": recorder, "player": player, "bag": bag, "clock_guard": clock_guard}
    finally:
        for n in (bridge, recorder, player):
            n.destroy_node()
        rclpy.try_shutdown()


# --- /joint_commands ----------------------------------------------------------------------------

@st.composite
def a_command(draw: st.DrawFn, now_ns: int) -> tuple[JointState, str]:
    """(command, what it is): "valid" for this tick; "bad" contents; "stale" (valid, another stamp)."""
    what = draw(st.sampled_from(["valid", "valid", "names", "length", "nan", "empty", "duplicate", "stale"]))
    names, efforts = list(JOINT_NAMES), [float(v) for v in draw(st.lists(st.floats(-50, 50), min_size=6,
                                                                            max_size=6))]
    if what == "names":
        names = draw(st.permutations(names)) if draw(st.booleans()) else [*names[:5], "neck"]
        if tuple(names) == JOINT_NAMES or set(names) == set(JOINT_NAMES):
            what = "valid"  # a permutation is valid: the bridge maps by name
    elif what == "length":
        efforts = efforts[: draw(st.integers(0, 5))] if draw(st.booleans()) else [*efforts, 1.0]
    elif what == "nan":
        efforts[draw(st.integers(0, 5))] = draw(st.sampled_from([math.nan, math.inf, -math.inf]))
    elif what == "empty":
        names, efforts = [], []
    elif what == "duplicate":
        names = [*names[:5], names[0]]
    msg = JointState(name=names, effort=efforts)
    stamp = now_ns
    if what == "stale":
        stamp = draw(st.sampled_from([0, max(now_ns - 1_000_000, 0), now_ns + 1_000_000, INT32 * 1_000_000_000]))
        if stamp == now_ns:
            stamp += 1
    msg.header.stamp = to_time(stamp)
    return msg, ("bad" if what not in ("valid", "stale") else what)


@FUZZ
@given(data=st.data())
def test_bridge_drops_and_counts_malformed_commands_and_holds_the_last_valid_efforts(
        nodes: dict[str, Any], data: st.DataObject) -> None:
    bridge: BridgeNode = nodes["bridge"]
    if bridge.sim.tick > 5000:
        bridge.sim.reset(*bridge.start_state)  # keep the robot near standing; the clock keeps counting
    for _ in range(data.draw(st.integers(1, 5))):
        tick, rejected, stale = bridge.sim.tick, bridge.validator.rejected_total, bridge.stale_commands
        held = bridge.efforts.copy()
        msg, what = data.draw(a_command(bridge.sim.clock_ns))
        bridge._on_command(serialize_message(msg))
        if what == "stale":
            assert bridge.sim.tick == tick and bridge.stale_commands == stale + 1
        elif what == "bad":  # dropped and counted; the tick is stepped on the last valid efforts
            assert bridge.validator.rejected_total == rejected + 1 and bridge.sim.tick == tick + 1
            assert np.array_equal(bridge.efforts, held)
        else:
            assert bridge.sim.tick == tick + 1 and np.all(np.isfinite(bridge.efforts))
        assert np.all(np.isfinite(bridge.sim.data.qpos))
    bridge._publish_diagnostics()


# --- /push --------------------------------------------------------------------------------------

@FUZZ
@given(data=st.one_of(st.lists(hostile_floats, max_size=6), st.lists(hostile_floats, min_size=3, max_size=3),
                      st.tuples(st.floats(0, 5), st.floats(0, 5), st.sampled_from([1e4, 1e4 + 1, 1e6, 1e308]))
                      .map(list)))
def test_bridge_drops_and_counts_malformed_pushes(nodes: dict[str, Any], data: list[float]) -> None:
    bridge: BridgeNode = nodes["bridge"]
    before, known = bridge.rejected_pushes, len(bridge.sim.pushes.pushes)
    bridge._on_push(wire(Float64MultiArray(data=data)))
    now = bridge.sim.clock_ns * 1e-9
    valid = (len(data) == 3 and all(math.isfinite(v) for v in data) and data[1] > max(data[0], now)
             and abs(data[2]) <= MAX_PUSH_FORCE_N)
    assert bridge.rejected_pushes == before + (0 if valid else 1)
    assert len(bridge.sim.pushes.pushes) == known + (1 if valid else 0)
    bridge.sim.pushes._pushes.clear()  # an accepted one would push the robot in the later examples


# --- /clock: the recorder (raw CDR) and the scenario player ------------------------------------

clock_stamps = st.tuples(st.integers(-INT32 - 1, INT32), st.integers(0, UINT32))


@FUZZ
@given(stamps=st.lists(clock_stamps, min_size=1, max_size=5))
def test_recorder_and_player_survive_any_clock(nodes: dict[str, Any], stamps: list[tuple[int, int]]) -> None:
    rec: Recorder = nodes["recorder"]
    player: ScenarioPlayer = nodes["player"]
    on_clock = rec._subs["/clock"].callback
    on_command = rec._subs["/joint_commands"].callback
    negative = rec.negative_clocks
    guard = nodes["clock_guard"]
    dropped = guard.dropped
    bridge: BridgeNode = nodes["bridge"]
    (time_source_sub,) = [s for s in bridge.subscriptions if s.topic_name == "/clock"]  # rclpy's TimeSource
    for sec, nanosec in stamps:
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = sec, nanosec
        raw = serialize_message(msg)
        on_clock(raw)  # raw=True: the callback takes the bytes
        on_command(serialize_message(JointState(name=["x"], effort=[math.nan])))  # recorded as it is
        player._on_clock(deserialize_message(raw, Clock))
        time_source_sub.callback(deserialize_message(raw, Clock))  # raised ValueError (< 0) unguarded
        if sec >= 0:
            assert bridge.get_clock().now().nanoseconds == sec * 1_000_000_000 + nanosec
    assert rec._sim_now_ns >= 0
    assert rec.negative_clocks - negative == sum(s * 1_000_000_000 + n < 0 for s, n in stamps)
    assert guard.dropped - dropped == sum(s < 0 for s, _n in stamps)


def test_the_fuzzed_bag_is_complete_and_readable(nodes: dict[str, Any]) -> None:
    rec: Recorder = nodes["recorder"]
    path = rec.close()
    info = bag_info(path)
    counts = {t["name"] if isinstance(t, dict) and "name" in t else str(t): t for t in info["topics"]}
    assert any("/joint_commands" in k for k in counts), info["topics"]

"""BlockRecorder's ticks without a command (the composed graph's: a state sent again before the
controller answers, a run stopped between state and command) against the per-tick path."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mujoco_bridge.bag.reader import open_reader
from mujoco_bridge.block_recorder import BlockRecorder
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.sim import BipedSim
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.inproc_recorder import InprocRecorder
from mujoco_bridge.state_cdr import JointStateCdr, StateCdr
from mujoco_bridge.state_msgs import JOINT_COMMANDS, REFERENCE

# Per tick: how many times its state goes out, and what answers it ("ref", "cmd" or None).
SCRIPT = [(1, "cmd"), (3, "cmd"), (1, "ref"), (2, "ref"), (1, None), (1, "cmd")] * 4 + [(2, None)]


def _run(bag: Path, block_ticks: int | None) -> None:
    robot = load_robot("nusbip")
    sim = BipedSim(robot, parse_terrain("flat"))
    rec = InprocRecorder(bag, robot=robot)
    block = None if block_ticks is None else BlockRecorder(rec, sim, block_ticks)
    state, cmd_cdr = StateCdr(sim), JointStateCdr(robot.joint_names, ("effort",))
    ref_cdr = JointStateCdr(robot.joint_names, ("position", "velocity"))
    rng = np.random.default_rng(3)
    n = len(robot.joint_names)
    for sends, answer in SCRIPT:
        stamp = sim.clock_ns
        for _ in range(sends):
            s = sim.sense()
            if block is not None:
                block.capture_state(stamp)
                continue
            truth = sim.ground_truth()
            rec.record_raw(stamp, state.state(stamp, s))
            rec.record_tf_joints(stamp, sim.joint_names, s.joint_position_rad)
            rec.record_raw(stamp, state.ground_truth(stamp, truth))
            w, x, y, z = truth.trunk_quat_wxyz
            rec.record_tf_base(stamp, truth.trunk_position_m, (x, y, z, w))
        if answer is None:
            continue  # nobody answered: the next state is this tick's again, or the run ends
        tau, q_ref, qd_ref = rng.normal(size=n), rng.normal(size=n), rng.normal(size=n)
        if block is not None:
            block.capture_command(tau, *((q_ref, qd_ref) if answer == "ref" else ()))
        else:
            payloads = [(JOINT_COMMANDS, cmd_cdr.encode(stamp, tau))]
            if answer == "ref":
                payloads.append((REFERENCE, ref_cdr.encode(stamp, q_ref, qd_ref)))
            rec.record_raw(stamp, payloads)
        sim.step(tau)
    if block is not None:
        block.close()
    else:
        rec.close()


def _messages(bag: Path) -> list[tuple[str, int, bytes]]:
    with open_reader(bag) as reader:
        return [(conn.topic, t, bytes(raw)) for conn, t, raw in reader.messages()]


@pytest.mark.parametrize("block_ticks", [100, 3, 1])
def test_states_sent_again_and_unanswered_are_recorded_as_per_tick(tmp_path: Path, block_ticks: int) -> None:
    _run(tmp_path / "ticks", None)
    _run(tmp_path / "blocks", block_ticks)
    ticks, blocks = _messages(tmp_path / "ticks"), _messages(tmp_path / "blocks")
    states = sum(sends for sends, _ in SCRIPT)
    assert sum(1 for topic, _, _ in ticks if topic == "/joint_states") == states
    assert len(blocks) == len(ticks)
    for i, (a, b) in enumerate(zip(ticks, blocks, strict=True)):
        assert a == b, f"message {i}: {a[0]} at {a[1]} differs"


def test_a_command_without_its_state_is_refused(tmp_path: Path) -> None:
    robot = load_robot("nusbip")
    sim = BipedSim(robot, parse_terrain("flat"))
    block = BlockRecorder(InprocRecorder(tmp_path / "bag", robot=robot), sim)
    with pytest.raises(RuntimeError, match="without the tick's capture_state"):
        block.capture_command(np.zeros(len(robot.joint_names)))
    block.close()


def test_a_flush_keeps_the_state_that_waits_for_its_command(tmp_path: Path) -> None:
    robot = load_robot("nusbip")
    sim = BipedSim(robot, parse_terrain("flat"))
    block = BlockRecorder(InprocRecorder(tmp_path / "bag", robot=robot), sim)
    n = len(robot.joint_names)
    for _ in range(3):
        sim.sense()
        block.capture_state(sim.clock_ns)
        block.capture_command(np.zeros(n))
        sim.step(np.zeros(n))
    sim.sense()
    block.capture_state(sim.clock_ns)
    block.flush()  # what a recorder does before a message from a subscription
    assert block.tick_open
    block.capture_command(np.ones(n))
    block.close()
    commands = [t for topic, t, _ in _messages(tmp_path / "bag") if topic == "/joint_commands"]
    assert commands == [0, 1_000_000, 2_000_000, 3_000_000]

"""The bridge and controller as real processes: lockstep, bad input, services, parameters."""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from graph_harness import node_process, stop, tfs, wait_until
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from mujoco_bridge.core.robot import JOINT_NAMES

RELIABLE = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)


class Probe:
    """A test node watching /clock and the bridge's /diagnostics."""

    def __init__(self) -> None:
        self.node: Node = rclpy.create_node("graph_probe")
        self.clock_ns = -1
        self.diag: dict[str, str] = {}
        self.node.create_subscription(Clock, "/clock", self._on_clock, QoSProfile(depth=10))
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, RELIABLE)
        self.commands = self.node.create_publisher(JointState, "/joint_commands", RELIABLE)

    def _on_clock(self, msg: Clock) -> None:
        self.clock_ns = msg.clock.sec * 1_000_000_000 + msg.clock.nanosec

    def _on_diag(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name.startswith("mujoco_bridge"):
                self.diag = {kv.key: kv.value for kv in status.values}

    def spin(self, seconds: float = 0.05) -> None:
        rclpy.spin_once(self.node, timeout_sec=seconds)

    def sim_time_after(self, wall_s: float) -> float:
        end = time.monotonic() + wall_s
        while time.monotonic() < end:
            self.spin()
        return self.clock_ns * 1e-9

    def call(self, service: str) -> Trigger.Response:
        client = self.node.create_client(Trigger, service)
        assert client.wait_for_service(timeout_sec=10.0), f"{service} not offered"
        future = client.call_async(Trigger.Request())
        rclpy.spin_until_future_complete(self.node, future, timeout_sec=10.0)
        self.node.destroy_client(client)
        result = future.result()
        assert result is not None
        return result


@pytest.fixture(scope="module")
def graph(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Probe]:
    logs = tmp_path_factory.mktemp("graph")
    bridge = node_process("mujoco_bridge", "start_wait_s:=0.0", log=logs / "bridge.log")
    controller = node_process("tfs_controller", "use_sim_time:=true", log=logs / "controller.log")
    rclpy.init()
    probe = Probe()
    try:
        assert wait_until(lambda: probe.clock_ns > 200_000_000, 30.0, probe.spin), (
            "the graph did not start stepping:\n" + Path(logs / "bridge.log").read_text()
        )
        yield probe
    finally:
        probe.node.destroy_node()
        rclpy.shutdown()
        codes = {"controller": stop(controller), "bridge": stop(bridge)}  # both stopped before judging
    assert codes == {"controller": 0, "bridge": 0}, (logs / "controller.log").read_text()[-2000:]


def test_lockstep_steps_on_every_command_without_late_ones(graph: Probe) -> None:
    t0 = graph.sim_time_after(0.1)
    t1 = graph.sim_time_after(1.5)
    assert t1 > t0 + 0.2, "sim time must advance while the controller answers"
    assert wait_until(lambda: "late_commands" in graph.diag, 5.0, graph.spin)
    assert graph.diag["late_commands"] == "0"
    assert graph.diag["mode"] == "lockstep"


def _command(names: list[str], efforts: list[float]) -> JointState:
    msg = JointState(name=names)
    msg.effort = efforts
    return msg


def test_malformed_commands_are_dropped_and_counted(graph: Probe) -> None:
    assert wait_until(lambda: "rejected_commands" in graph.diag, 5.0, graph.spin)
    before = int(graph.diag["rejected_commands"])
    names = list(JOINT_NAMES)
    bad = [
        _command([*names[:-1], "tail_joint"], [0.0] * 6),  # unknown joint
        _command(names, [0.0] * 5),  # wrong length
        _command(names, [0.0, math.nan, 0.0, 0.0, 0.0, 0.0]),
        _command(names, [0.0, 0.0, math.inf, 0.0, 0.0, 0.0]),
    ]
    for msg in bad:
        graph.commands.publish(msg)
    assert wait_until(lambda: int(graph.diag.get("rejected_commands", 0)) >= before + 4, 10.0, graph.spin)
    for reason in ("unknown_joint", "length_mismatch", "non_finite_effort"):
        assert int(graph.diag.get(f"rejected_{reason}", 0)) >= 1, graph.diag
    t0 = graph.sim_time_after(0.1)
    assert graph.sim_time_after(1.0) > t0, "the simulation goes on after bad commands"


def test_parameter_out_of_range_or_nan_is_refused_and_old_value_kept(graph: Probe) -> None:
    before = tfs("param", "get", "/mujoco_bridge", "lockstep_deadline_s")
    assert before.returncode == 0, before.stderr
    for value in ("-1", "nan", "1e9"):
        r = tfs("param", "set", "/mujoco_bridge", "lockstep_deadline_s", value)
        assert r.returncode == 1, r.stdout + r.stderr
        assert "refused" in r.stderr and "lockstep_deadline_s" in r.stderr, r.stderr
    after = tfs("param", "get", "/mujoco_bridge", "lockstep_deadline_s")
    assert after.stdout == before.stdout
    ok = tfs("param", "set", "/mujoco_bridge", "lockstep_deadline_s", "0.2")
    assert ok.returncode == 0, ok.stderr
    assert tfs("param", "get", "/mujoco_bridge", "lockstep_deadline_s").stdout.strip() == "0.2"
    read_only = tfs("param", "set", "/mujoco_bridge", "control_rate_hz", "500.0")
    assert read_only.returncode == 1 and "read-only" in read_only.stderr, read_only.stderr


def test_pause_stops_the_clock_and_resume_restarts_it(graph: Probe) -> None:
    assert graph.call("/mujoco_bridge/pause").success
    t0 = graph.sim_time_after(0.3)
    t1 = graph.sim_time_after(0.7)
    assert t1 == pytest.approx(t0, abs=1e-9)
    assert graph.call("/mujoco_bridge/resume").success
    assert graph.sim_time_after(1.0) > t1


def test_reset_never_rewinds_the_clock(graph: Probe) -> None:
    t0 = graph.sim_time_after(0.3)
    response = graph.call("/mujoco_bridge/reset")
    assert response.success, response.message
    t1 = graph.sim_time_after(1.0)
    assert t1 > t0

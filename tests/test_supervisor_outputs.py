"""The supervisor's two outputs that are no pattern parameters, at the nodes that take them.

The swing sole's slope: /tfs_pattern_gen's ``slope_rad``, carried on /tfs_pattern.
The stance phase shift: /tfs_controller/phase_shift_s (std_msgs/Float64, s).
The whole path from the supervisor: tests/test_supervisor_graph.py (a graph of its own).
"""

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
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64, Float64MultiArray

from tfs_controller.controller_node import PHASE_SHIFT_TOPIC
from tfs_pattern_gen.core.pattern_msg import HEADER_FIELDS

SLOPE = HEADER_FIELDS.index("slope_rad")
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


class Probe:
    """Watches /tfs_pattern and the controller's /diagnostics; publishes phase shifts."""

    def __init__(self) -> None:
        self.node: Node = rclpy.create_node("supervisor_outputs_probe")
        self.slopes: list[float] = []
        self.diag: dict[str, str] = {}
        self.node.create_subscription(Float64MultiArray, "/tfs_pattern", self._on_pattern, LATCHED)
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, RELIABLE)
        self.shifts = self.node.create_publisher(Float64, PHASE_SHIFT_TOPIC, RELIABLE)

    def _on_pattern(self, msg: Float64MultiArray) -> None:
        self.slopes.append(float(msg.data[SLOPE]))

    def _on_diag(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name.startswith("tfs_controller"):
                self.diag = {kv.key: kv.value for kv in status.values}

    def spin(self) -> None:
        rclpy.spin_once(self.node, timeout_sec=0.05)


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Probe, Path]]:
    logs = tmp_path_factory.mktemp("nodes")
    procs = {
        "pattern_gen": node_process("tfs_pattern_gen", log=logs / "pattern_gen.log"),
        "controller": node_process("tfs_controller", log=logs / "controller.log"),  # stand mode, wall clock
    }
    rclpy.init()
    probe = Probe()
    try:
        assert wait_until(lambda: bool(probe.slopes) and bool(probe.diag), 30.0, probe.spin), (
            (logs / "pattern_gen.log").read_text() + (logs / "controller.log").read_text())
        yield probe, logs
    finally:
        probe.node.destroy_node()
        rclpy.shutdown()
        codes = {name: stop(p) for name, p in procs.items()}
    assert codes == {"pattern_gen": 0, "controller": 0}, codes


def test_pattern_gen_refuses_a_bad_slope_and_republishes_a_good_one(nodes: tuple[Probe, Path]) -> None:
    probe, _ = nodes
    assert probe.slopes[-1] == 0.0  # x_sym's file: level ground
    for bad in ("nan", "1.0"):
        r = tfs("param", "set", "/tfs_pattern_gen", "slope_rad", bad)
        assert r.returncode == 1 and "refused" in r.stderr and "slope_rad" in r.stderr, r.stdout + r.stderr
    assert tfs("param", "get", "/tfs_pattern_gen", "slope_rad").stdout.strip() == "0.0"
    ok = tfs("param", "set", "/tfs_pattern_gen", "slope_rad", "0.1")
    assert ok.returncode == 0, ok.stderr
    assert wait_until(lambda: probe.slopes[-1] == 0.1, 10.0, probe.spin), probe.slopes
    assert tfs("param", "get", "/tfs_pattern_gen", "slope_rad").stdout.strip() == "0.1"


def test_controller_applies_a_phase_shift_and_drops_bad_ones(nodes: tuple[Probe, Path]) -> None:
    probe, logs = nodes
    assert wait_until(lambda: probe.node.count_subscribers(PHASE_SHIFT_TOPIC) >= 1, 10.0, probe.spin)
    # A shift waits for the pattern change it goes with (the next /tfs_pattern): one change each.
    for value, slope in ((math.nan, None), (10.0, "0.02"), (0.1, "0.03")):  # 10 s: beyond x_sym's 1.44 s cycle
        probe.shifts.publish(Float64(data=value))
        time.sleep(0.3)
        if slope is not None:
            assert tfs("param", "set", "/tfs_pattern_gen", "slope_rad", slope).returncode == 0

    def counted() -> bool:
        return probe.diag.get("phase_shifts") == "1" and probe.diag.get("dropped_phase_shifts") == "2"

    assert wait_until(counted, 10.0, probe.spin), probe.diag
    assert wait_until(lambda: "phase_shift_s dropped" in (logs / "controller.log").read_text(), 5.0,
                      lambda: time.sleep(0.1))

"""A supervisor decision made before the pattern generator is discovered is held, not lost.

On a loaded machine discovery can finish after the first decisions (CI saw a slope change never
reach /tfs_pattern): the request would go to no server and never be answered. The supervisor holds
the latest value of each change and sends them once the parameter services appear.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import rclpy
from graph_harness import node_process, stop, wait_for_text, wait_until
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from tfs_controller import gait_event_msg
from tfs_controller.core.supervisor import GaitEvent
from tfs_pattern_gen.core.pattern_msg import pattern_from_array

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
TOUCHDOWN = GaitEvent(kind="touchdown", time_s=1.0, stance=1, joint_position_rad=(0.0,) * 6, imu_pitch_rad=0.0,
                      since_touchdown_s=0.0, step_period_s=0.7)


@pytest.mark.timeout(180)
def test_a_change_decided_before_the_pattern_generator_appears_reaches_it(tmp_path: Path) -> None:
    supervisor = node_process("tfs_supervisor", "step_scale_at:=touchdown", log=tmp_path / "supervisor.log")
    pattern_gen = None
    rclpy.init()
    node = rclpy.create_node("supervisor_discovery_probe")
    r_i: list[float] = []

    def on_pattern(msg: Float64MultiArray) -> None:
        r_i.append(pattern_from_array(msg.data)[0].R_I)

    node.create_subscription(Float64MultiArray, "/tfs_pattern", on_pattern, LATCHED)
    events = node.create_publisher(JointState, "/gait_events", RELIABLE)
    try:
        def spin() -> None:
            rclpy.spin_once(node, timeout_sec=0.05)

        assert wait_until(lambda: events.get_subscription_count() >= 1, 60.0, spin)
        # Through this probe's own client, discovered already: a new `tfs param` participant has
        # to discover the supervisor first, which late in a loaded test run took over 10 s once.
        client = AsyncParameterClient(node, "/tfs_supervisor")
        assert wait_until(client.services_are_ready, 60.0, spin)
        future = client.set_parameters([Parameter("step_scale", value=1.1)])
        assert wait_until(future.done, 30.0, spin) and future.result().results[0].successful
        events.publish(gait_event_msg.to_msg(TOUCHDOWN))  # method 1 at touch-down: R_I = R_II = 1.1
        wait_for_text(tmp_path / "supervisor.log", "held until its parameter services appear", 30.0)
        time.sleep(1.0)
        pattern_gen = node_process("tfs_pattern_gen", log=tmp_path / "pattern_gen.log")
        assert wait_until(lambda: bool(r_i) and r_i[-1] == pytest.approx(1.1), 60.0, spin), (
            r_i, (tmp_path / "supervisor.log").read_text()[-2000:])
    finally:
        node.destroy_node()
        rclpy.shutdown()
        codes = [stop(p) for p in (supervisor, pattern_gen) if p is not None]
    assert codes == [0, 0], codes

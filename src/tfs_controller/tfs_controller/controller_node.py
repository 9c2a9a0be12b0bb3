"""/tfs_controller: answers each state tick with joint efforts (message plumbing only)."""

from __future__ import annotations

import array
import sys
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import Imu, JointState

from mujoco_bridge.core.robot import JOINT_NAMES, load_robot
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.ros_params import declare_params
from tfs_controller.controller_params import CONTROLLER_PARAMS
from tfs_controller.core.imu import pitch_from_quaternion
from tfs_controller.core.standing import JOINTS_PER_LEG, StandingController, StandingGains
from tfs_controller.core.tick_sync import TickSync

RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


class ControllerNode(Node):
    def __init__(self) -> None:
        super().__init__("tfs_controller")
        p = declare_params(self, CONTROLLER_PARAMS, self._on_params)
        robot = load_robot(p["robot"])
        self._auto = StandingGains.for_robot(robot.total_mass_kg(), robot.thigh.length_m + robot.shank.length_m)
        self.controller = StandingController(self._gains_from(p))
        self._params = dict(p)
        self.sync = TickSync(("joints", "imu"))
        self.ticks = 0
        self.msg_cmd = JointState(name=list(JOINT_NAMES))
        self.pub_cmd = self.create_publisher(JointState, "/joint_commands", RELIABLE)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", RELIABLE)
        sensor = qos_profile_sensor_data
        self.hot_subscriptions = [
            self.create_subscription(JointState, "/joint_states", lambda m: self._on_part("joints", m), sensor),
            self.create_subscription(Imu, "/imu", lambda m: self._on_part("imu", m), sensor),
        ]
        self.create_timer(1.0, self._publish_diagnostics)

    def _gains_from(self, p: dict[str, Any]) -> StandingGains:
        """A gain of 0 in the parameters means: the rule derived from the robot file."""
        auto = self._auto

        def pick(value: float, derived: float) -> float:
            return value if value > 0.0 else derived

        kp = [pick(p[f"kp_{j}_nm_rad"], auto.kp_nm_rad[i]) for i, j in enumerate(JOINTS_PER_LEG)]
        kd = [pick(p[f"kd_{j}_nm_s_rad"], auto.kd_nm_s_rad[i]) for i, j in enumerate(JOINTS_PER_LEG)]
        return StandingGains(
            (kp[0], kp[1], kp[2]),
            (kd[0], kd[1], kd[2]),
            pick(p["kp_pitch_nm_rad"], auto.kp_pitch_nm_rad),
            pick(p["kd_pitch_nm_s_rad"], auto.kd_pitch_nm_s_rad),
        )

    def _on_params(self, changes: dict[str, Any]) -> None:
        merged = {**self._params, **changes}
        self.controller = StandingController(self._gains_from(merged))
        self._params = merged

    def _on_part(self, kind: str, msg: Any) -> None:
        stamp = msg.header.stamp
        parts = self.sync.put(kind, stamp.sec * 1_000_000_000 + stamp.nanosec, msg)
        if parts is None:
            return
        joints: JointState = parts["joints"]
        imu: Imu = parts["imu"]
        q = imu.orientation
        tau = self.controller.torques(
            np.asarray(joints.position),
            np.asarray(joints.velocity),
            pitch_from_quaternion(q.x, q.y, q.z, q.w),
            imu.angular_velocity.y,
        )
        cmd = self.msg_cmd
        cmd.header.stamp = stamp
        cmd.effort = array.array("d", tau.tobytes())
        self.pub_cmd.publish(cmd)
        self.ticks += 1

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(
            level=DiagnosticStatus.OK, name="tfs_controller: standing", message="standing",
            values=[
                KeyValue(key="ticks", value=str(self.ticks)),
                KeyValue(key="stale_sensor_messages", value=str(self.sync.dropped_stale)),
            ],
        )
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)


def main(argv: list[str] | None = None) -> int:
    return run_node("tfs_controller", ControllerNode, lambda n: n.hot_subscriptions, argv=argv)


if __name__ == "__main__":
    sys.exit(main())

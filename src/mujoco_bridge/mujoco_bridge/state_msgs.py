"""The bridge's messages, built from a BipedSim; shared by the ROS node and in-process runs.

Both paths fill the same rclpy message objects, so a bag recorded in-process
(serialized with rclpy.serialization, no DDS involved) holds exactly what the
graph would have published. The objects are reused from tick to tick:
building fresh messages costs more than the physics.
"""

from __future__ import annotations

import array
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState

from mujoco_bridge.core.robot import CONTACT_POINTS, FEET
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N, BipedSim


@dataclass(frozen=True)
class Topic:
    name: str
    msg_type: Any
    type_name: str  # "pkg/msg/Type", as bags name it
    per_tick: bool  # False: ground truth, published every ground_truth_decimation ticks
    qos: QoSProfile


SENSOR_QOS = qos_profile_sensor_data  # best effort, keep last 5: as ROS 2 drivers publish sensors
RELIABLE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# /clock reliable and deeper than rclcpp's ClockQoS, so a recorder that stalls for a
# few ticks loses none; time sources subscribe best effort, which matches it.
CLOCK_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


CLOCK = Topic("/clock", Clock, "rosgraph_msgs/msg/Clock", True, CLOCK_QOS)
JOINT_STATES = Topic("/joint_states", JointState, "sensor_msgs/msg/JointState", True, SENSOR_QOS)
IMU = Topic("/imu", Imu, "sensor_msgs/msg/Imu", True, SENSOR_QOS)
FOOT_CONTACTS = Topic("/foot_contacts", JointState, "sensor_msgs/msg/JointState", True, SENSOR_QOS)
# Sensed: the ankle 6-axis force/torque sensors (BipedSim.sense), in each sensor's own frame.
ANKLE_FT = {f: Topic(f"/{f}_ankle_ft", WrenchStamped, "geometry_msgs/msg/WrenchStamped", True, SENSOR_QOS)
            for f in FEET}
FOOT_WRENCH = {f: Topic(f"/{f}_foot/wrench", WrenchStamped, "geometry_msgs/msg/WrenchStamped", False, SENSOR_QOS)
               for f in FEET}
ODOM = Topic("/ground_truth/odom", Odometry, "nav_msgs/msg/Odometry", False, SENSOR_QOS)
COM = Topic("/ground_truth/com", PointStamped, "geometry_msgs/msg/PointStamped", False, SENSOR_QOS)
PUSH = Topic("/ground_truth/push", WrenchStamped, "geometry_msgs/msg/WrenchStamped", False, SENSOR_QOS)
# Reliable and, like /clock, deep enough that a recorder stalled for 0.1 s by a busy machine loses none.
COMMAND_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
JOINT_COMMANDS = Topic("/joint_commands", JointState, "sensor_msgs/msg/JointState", True, COMMAND_QOS)
# What the walking controller followed at each tick (pattern targets and rates): for analysis (fig. 4.9).
REFERENCE = Topic("/tfs_controller/reference", JointState, "sensor_msgs/msg/JointState", True, SENSOR_QOS)

# Publication order within a tick: /joint_states last, the controller's trigger.
STATE_TOPICS: tuple[Topic, ...] = (CLOCK, IMU, FOOT_CONTACTS, *ANKLE_FT.values(), JOINT_STATES)
GROUND_TRUTH_TOPICS: tuple[Topic, ...] = (*FOOT_WRENCH.values(), ODOM, COM, PUSH)


def to_time(ns: int) -> Time:
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def stamp_ns(t: Time) -> int:
    return int(t.sec) * 1_000_000_000 + int(t.nanosec)


def doubles(values: Any) -> array.array:
    """rclpy takes array('d') for float64[] fields without a per-element check."""
    out = array.array("d")
    out.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return out


class StateMessages:
    """Fills the bridge's messages from the simulation, one tick at a time."""

    def __init__(self, sim: BipedSim) -> None:
        self.sim = sim
        self.clock = Clock()
        self.joints = JointState(name=list(sim.joint_names))
        self.imu = Imu()
        self.imu.header.frame_id = "imu"
        self.contacts = JointState(name=list(CONTACT_POINTS))  # position: switch 0/1, effort: normal force N
        self.ankle_ft = {f: WrenchStamped() for f in FEET}
        for f in FEET:
            self.ankle_ft[f].header.frame_id = f"{f}_ankle_ft"
        self.wrench = {f: WrenchStamped() for f in FEET}
        for f in FEET:
            self.wrench[f].header.frame_id = "world"  # force on the foot, torque about the ankle
        self.odom = Odometry()
        self.odom.header.frame_id = "world"
        self.odom.child_frame_id = "trunk"
        self.com = PointStamped()
        self.com.header.frame_id = "world"
        self.push = WrenchStamped()
        self.push.header.frame_id = "trunk"

    def state(self) -> Iterator[tuple[Topic, Any]]:
        """The sensed state of the current tick (what a controller may use)."""
        stamp = to_time(self.sim.clock_ns)
        self.clock.clock = stamp
        yield CLOCK, self.clock
        s = self.sim.sense()
        imu = self.imu
        imu.header.stamp = stamp
        o = imu.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in s.imu_orientation_xyzw)
        w = imu.angular_velocity
        w.x, w.y, w.z = (float(v) for v in s.imu_angular_velocity_rad_s)
        a = imu.linear_acceleration
        a.x, a.y, a.z = (float(v) for v in s.imu_linear_acceleration_m_s2)
        yield IMU, imu
        c = self.contacts
        c.header.stamp = stamp
        c.position = doubles(s.contact_normal_force_n > CONTACT_THRESHOLD_N)
        c.effort = doubles(s.contact_normal_force_n)
        yield FOOT_CONTACTS, c
        for i, f in enumerate(FEET):
            m = self.ankle_ft[f]
            m.header.stamp = stamp
            m.wrench.force.x, m.wrench.force.y, m.wrench.force.z = (float(v) for v in s.ankle_force_n[i])
            m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z = (float(v) for v in s.ankle_torque_nm[i])
            yield ANKLE_FT[f], m
        j = self.joints
        j.header.stamp = stamp
        j.position = doubles(s.joint_position_rad)
        j.velocity = doubles(s.joint_velocity_rad_s)
        j.effort = doubles(s.joint_effort_nm)
        yield JOINT_STATES, j

    def ground_truth(self) -> Iterator[tuple[Topic, Any]]:
        """Analysis-only messages of the current tick."""
        stamp = to_time(self.sim.clock_ns)
        g = self.sim.ground_truth()
        for f in FEET:
            m = self.wrench[f]
            m.header.stamp = stamp
            m.wrench.force.x, m.wrench.force.y, m.wrench.force.z = (float(v) for v in g.foot_force_n[f])
            m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z = (float(v) for v in g.foot_torque_nm[f])
            yield FOOT_WRENCH[f], m
        o = self.odom
        o.header.stamp = stamp
        pose = o.pose.pose
        pose.position.x, pose.position.y, pose.position.z = (float(v) for v in g.trunk_position_m)
        qw, qx, qy, qz = (float(v) for v in g.trunk_quat_wxyz)
        pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = qx, qy, qz, qw
        tw = o.twist.twist
        tw.linear.x, tw.linear.y, tw.linear.z = (float(v) for v in g.trunk_linear_velocity_m_s)
        tw.angular.x, tw.angular.y, tw.angular.z = (float(v) for v in g.trunk_angular_velocity_rad_s)
        yield ODOM, o
        self.com.header.stamp = stamp
        p = self.com.point
        p.x, p.y, p.z = (float(v) for v in g.com_position_m)
        yield COM, self.com
        self.push.header.stamp = stamp
        self.push.wrench.force.x = g.push_force_n
        yield PUSH, self.push

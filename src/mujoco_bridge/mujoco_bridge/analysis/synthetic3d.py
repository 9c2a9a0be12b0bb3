"""A scripted (kinematic) 3D walk with known answers, for testing the 3D analysis and render.

The sagittal motion is ``synthetic.sagittal_tick``'s (the planar scripted walk). On top,
the hip centre sways toward the stance foot and back in a half sine per step:
``y = +-A sin(pi s / Ts)`` (+ in left stance), so the lateral speed is largest at each
touch-down (``+-A pi / Ts``) and zero mid-step, as thesis figs 6.10-6.11. The trunk
stays upright and unturned; each leg's hip roll puts its foot on the foot's own line
(``y = +-hip_spacing_m / 2``), its ankle roll keeps the sole flat, the hip yaws stay 0.
The bag has the 3D robot's twelve joints, the controller's reference topic (the hip
roll reference is ``HIP_ROLL_REFERENCE_GAIN`` times the hip roll, the others 0.01 rad
off), /robot_description and /tf.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from sensor_msgs.msg import JointState

from mujoco_bridge.analysis.synthetic import ScriptedWalk, _ik, _messages, sagittal_tick
from mujoco_bridge.core.robot import CONTACT_POINTS, FEET, RobotSpec
from mujoco_bridge.inproc_recorder import InprocRecorder
from mujoco_bridge.state_msgs import (
    CLOCK,
    COM,
    FOOT_CONTACTS,
    FOOT_WRENCH,
    IMU,
    JOINT_COMMANDS,
    JOINT_STATES,
    ODOM,
    PUSH,
    REFERENCE,
    doubles,
    to_time,
)

G = 9.81
COM_ABOVE_HIP_M = 0.05  # the scripted CoM: the hip centre, raised (the analysis needs no more)
# The hip roll reference is the scripted roll times this (thesis fig. 6.3: the hip roll follows its
# reference's shape with another amplitude); the other joints' reference is 0.01 rad off.
HIP_ROLL_REFERENCE_GAIN = 1.2


@dataclass
class ScriptedWalk3D(ScriptedWalk):
    """A small robot's scripted walk (defaults for hoap1: 0.2 m legs) with a lateral sway."""

    duration_s: float = 3.0
    step_period_s: float = 0.5
    step_length_m: float = 0.08
    v_offset0: float = 0.05
    sway_m: float = 0.02  # A: the hip centre's lateral excursion toward the stance foot
    clearance_m: float = 0.02  # swing foot lift mid-step
    lateral_touchdown_speeds: list[float] = field(default_factory=list)  # filled by record, one per touch-down

    @property
    def lateral_touchdown_speed(self) -> float:
        """|v_y| at every touch-down: A pi / Ts."""
        return self.sway_m * math.pi / self.step_period_s


@dataclass(frozen=True)
class Pose3D:
    """One tick of the 3D walk: hip centre, its velocity and acceleration, the joint angles."""

    position_m: tuple[float, float, float]
    velocity_m_s: tuple[float, float, float]
    accel_m_s2: tuple[float, float]  # forward, lateral
    joints: dict[str, float]


def _leg_to(robot: RobotSpec, dx: float, dy: float, dz: float, knee_free: bool) -> tuple[float, float, float]:
    """(hip roll, hip pitch, knee) putting the ankle at (dx, dy, dz) from the hip joint.

    Roll turns the leg's plane about x (a positive roll swings the foot to +y); in that plane
    the leg reaches down ``hypot(dy, dz)``: a straight leg (stance) or the planar inverse kinematics."""
    roll = math.atan2(dy, -dz)
    down = -math.hypot(dy, dz)
    if not knee_free:
        return roll, math.asin(-dx / (robot.thigh.length_m + robot.shank.length_m)), 0.0
    hip, knee = _ik(robot, dx, down)
    return roll, hip, knee


def pose_3d(robot: RobotSpec, w: ScriptedWalk3D, tick: int) -> tuple[Pose3D, bool, str]:
    """The walk at ``tick``: pose, whether a step starts there, the stance foot."""
    st = sagittal_tick(w, tick)
    ts, big_l = w.step_period_s, w.step_length_m
    sign = 1.0 if st.stance == "left" else -1.0
    arc = math.pi * st.s / ts
    rate = math.pi / ts
    y = sign * w.sway_m * math.sin(arc)
    vy = sign * w.sway_m * rate * math.cos(arc)
    ay = -sign * w.sway_m * rate * rate * math.sin(arc)
    leg = robot.thigh.length_m + robot.shank.length_m
    ankle_z = robot.foot.height_m
    # Each foot stays on its own line under its hip at rest: from the hip joint, the foot is -y aside.
    dx = st.a_x - st.x
    dz = -math.sqrt(leg * leg - dx * dx - y * y)
    z = ankle_z - dz
    roll_st, hip_st, _ = _leg_to(robot, dx, -y, dz, knee_free=False)
    sw_x = st.a_x - big_l + 2 * big_l * st.s / ts
    sw_z = ankle_z + w.clearance_m * math.sin(arc)
    roll_sw, hip_sw, knee_sw = _leg_to(robot, sw_x - st.x, -y, sw_z - z, knee_free=True)
    q: dict[str, float] = {}
    for side, roll, hip, knee in ((st.stance, roll_st, hip_st, 0.0), (st.swing, roll_sw, hip_sw, knee_sw)):
        q |= {f"{side}_hip_yaw": 0.0, f"{side}_hip_roll": roll, f"{side}_hip": hip, f"{side}_knee": knee,
              f"{side}_ankle": -(hip + knee), f"{side}_ankle_roll": -roll}  # soles flat
    pose = Pose3D((st.x, y, z), (st.v, vy, 0.0), (st.acc, ay), q)
    return pose, st.starts_step, st.stance


def record_scripted_walk_3d(bag_dir: Path, robot: RobotSpec, walk: ScriptedWalk3D | None = None,
                            describe: bool = True) -> ScriptedWalk3D:
    """Write the scripted 3D walk in the bridge's topics to ``bag_dir``; ``describe``: with
    /robot_description and /tf, as a walk records them."""
    if not robot.is_3d:
        raise ValueError(f"robot {robot.name} is planar: the 3D scripted walk needs a 3D robot")
    w = walk or ScriptedWalk3D()
    names = robot.joint_names
    msgs = _messages(names)
    ref = JointState(name=list(names))
    cmd = JointState(name=list(names), effort=doubles(np.zeros(len(names))))
    mass, ft = robot.total_mass_kg(), robot.foot
    n = round(w.duration_s * w.rate_hz) + 1
    period_ns = round(1e9 / w.rate_hz)
    previous_ref: np.ndarray | None = None
    with InprocRecorder(bag_dir, robot=robot if describe else None) as rec:
        for tick in range(n):
            pose, starts, stance = pose_3d(robot, w, tick)
            if starts:
                w.touchdowns_s.append(tick / w.rate_hz)
                w.touchdown_speeds.append(pose.velocity_m_s[0])
                w.lateral_touchdown_speeds.append(pose.velocity_m_s[1])
            phase = (tick / w.rate_hz) % w.step_period_s / w.step_period_s
            cop = -0.5 * ft.heel_length_m + (0.5 * ft.heel_length_m + 0.8 * ft.toe_length_m) * phase  # heel to toe
            fx, fy, fz = mass * pose.accel_m_s2[0], mass * pose.accel_m_s2[1], mass * G
            stamp_ns = tick * period_ns
            stamp = to_time(stamp_ns)
            msgs.clock.clock = stamp
            rec.record(CLOCK, msgs.clock, stamp_ns)
            msgs.imu.header.stamp = stamp
            msgs.imu.orientation.w = 1.0
            rec.record(IMU, msgs.imu, stamp_ns)
            span = ft.toe_length_m + ft.heel_length_m
            heel_f, toe_f = fz * (ft.toe_length_m - cop) / span / 2, fz * (ft.heel_length_m + cop) / span / 2
            point_f = [(heel_f if "heel" in p else toe_f) if p.startswith(stance) else 0.0 for p in CONTACT_POINTS]
            c = msgs.contacts
            c.header.stamp = stamp
            c.position = doubles(np.array(point_f) > 1.0)
            c.effort = doubles(point_f)
            rec.record(FOOT_CONTACTS, c, stamp_ns)
            j = msgs.joints
            j.header.stamp = stamp
            j.position = doubles([pose.joints[nm] for nm in names])
            j.velocity = doubles(np.zeros(len(names)))
            j.effort = doubles(np.zeros(len(names)))
            rec.record(JOINT_STATES, j, stamp_ns)
            for f in FEET:
                m = msgs.wrench[f]
                m.header.stamp = stamp
                on = f == stance
                m.wrench.force.x, m.wrench.force.y, m.wrench.force.z = (fx, fy, fz) if on else (0.0, 0.0, 0.0)
                # about the ankle, of the force at the CoP on the sole (height_m below the ankle, on its line)
                torque = (ft.height_m * fy, -ft.height_m * fx - cop * fz, cop * fy) if on else (0.0, 0.0, 0.0)
                m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z = torque
                rec.record(FOOT_WRENCH[f], m, stamp_ns)
            o = msgs.odom
            o.header.stamp = stamp
            p = o.pose.pose.position
            p.x, p.y, p.z = pose.position_m
            o.pose.pose.orientation.w = 1.0
            o.twist.twist.linear.x, o.twist.twist.linear.y, o.twist.twist.linear.z = pose.velocity_m_s
            rec.record(ODOM, o, stamp_ns)
            msgs.com.header.stamp = stamp
            msgs.com.point.x, msgs.com.point.y = pose.position_m[0], pose.position_m[1]
            msgs.com.point.z = pose.position_m[2] + COM_ABOVE_HIP_M
            rec.record(COM, msgs.com, stamp_ns)
            msgs.push.header.stamp = stamp
            rec.record(PUSH, msgs.push, stamp_ns)
            target = np.array([pose.joints[nm] * HIP_ROLL_REFERENCE_GAIN if nm.endswith("_hip_roll")
                               else pose.joints[nm] + 0.01 for nm in names])
            ref.header.stamp = stamp
            ref.position = doubles(target)
            ref.velocity = doubles((target - previous_ref) * w.rate_hz if previous_ref is not None
                                   else np.zeros(len(names)))
            previous_ref = target
            rec.record(REFERENCE, ref, stamp_ns)
            cmd.header.stamp = stamp
            rec.record(JOINT_COMMANDS, cmd, stamp_ns)
    w.touchdowns_s = w.touchdowns_s[1:]  # t = 0 is the start, not a touch-down
    w.touchdown_speeds = w.touchdown_speeds[1:]
    w.lateral_touchdown_speeds = w.lateral_touchdown_speeds[1:]
    return w

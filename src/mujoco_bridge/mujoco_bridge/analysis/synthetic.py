"""Bags with known answers for testing the analysis: a scripted (kinematic) walk and a standing run.

The scripted walk is not physics: the hip follows a prescribed "U" velocity
profile over straight stance legs, the swing foot is placed by inverse
kinematics, and the contact forces are made up to match (weight on the
stance foot, centre of pressure rolling heel to toe). Its touch-downs,
touch-down speeds (converging geometrically to a fixed point with a known
multiplier) and X = 0 instants are therefore known exactly.
The 3D scripted walk (``synthetic3d``) is this sagittal walk (``sagittal_tick``)
with a lateral sway.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any, cast

import numpy as np
from sensor_msgs.msg import JointState

from mujoco_bridge.core.robot import CONTACT_POINTS, FEET, JOINT_NAMES, RobotSpec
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
    RELIABLE_QOS,
    StateMessages,
    Topic,
    doubles,
    to_time,
)

REFERENCE = Topic("/pattern/reference", JointState, "sensor_msgs/msg/JointState", True, RELIABLE_QOS)
G = 9.81


def _messages(joint_names: tuple[str, ...]) -> StateMessages:
    """The bridge's message objects without a simulation (StateMessages reads only its joint names)."""
    return StateMessages(cast(Any, SimpleNamespace(joint_names=joint_names)))


@dataclass
class ScriptedWalk:
    """Parameters of the scripted walk and, after ``record``, what it did."""

    duration_s: float = 3.0
    step_period_s: float = 0.7
    step_length_m: float = 0.3
    v_offset0: float = 0.2  # touch-down speed excess of the first step over the fixed point
    multiplier: float = 0.5  # the excess shrinks by this factor per step
    rate_hz: float = 1000.0
    touchdowns_s: list[float] = field(default_factory=list)  # filled by record()
    touchdown_speeds: list[float] = field(default_factory=list)

    @property
    def mean_speed(self) -> float:
        return self.step_length_m / self.step_period_s

    @property
    def fixed_point(self) -> float:
        return 1.25 * self.mean_speed  # v(s) = vm (1 + 0.25 cos(2 pi s / Ts)) at s = 0


def _ik(robot: RobotSpec, dx: float, dz: float) -> tuple[float, float]:
    """Hip and knee angles putting the ankle at (dx, dz) from the hip (knee >= 0)."""
    l1, l2 = robot.thigh.length_m, robot.shank.length_m
    r = min(math.hypot(dx, dz), l1 + l2 - 1e-6)
    k = math.acos(max(-1.0, min(1.0, (r * r - l1 * l1 - l2 * l2) / (2 * l1 * l2))))
    psi = math.atan2(-dx, -dz)
    return psi - math.atan2(l2 * math.sin(k), l1 + l2 * math.cos(k)), k


@dataclass(frozen=True)
class SagittalTick:
    """The scripted walk's sagittal state at one tick."""

    t: float
    k: int  # step number (the first stance foot is the left)
    s: float  # time since the step's touch-down
    stance: str
    swing: str
    a_x: float  # stance ankle x
    x: float  # hip x
    v: float  # hip forward velocity
    acc: float
    starts_step: bool  # a touch-down (or the start)


def sagittal_tick(w: ScriptedWalk, tick: int) -> SagittalTick:
    """The "U" velocity profile over a straight stance leg, its touch-down speeds converging geometrically."""
    ts, big_l = w.step_period_s, w.step_length_m
    vm, amp = w.mean_speed, 0.25
    stance_ankle_x = big_l / 2.0  # the first stance foot (left) is ahead of the hip by L/2
    t = tick / w.rate_hz
    k, s = divmod(t, ts)
    k = int(k)
    a_x = stance_ankle_x + k * big_l
    d = w.v_offset0 * w.multiplier ** k
    ph = 2 * math.pi * s / ts
    wave = ts / (2 * math.pi) * math.sin(ph)  # integral of cos(ph) over the step so far
    x = a_x - big_l / 2 + vm * (s + amp * wave) + d * wave
    v = vm * (1 + amp * math.cos(ph)) + d * math.cos(ph)
    acc = -(vm * amp + d) * math.sin(ph) * 2 * math.pi / ts
    starts = (s < 0.5 / w.rate_hz and k > 0) or tick == 0
    return SagittalTick(t, k, s, FEET[k % 2], FEET[(k + 1) % 2], a_x, x, v, acc, starts)


def record_scripted_walk(bag_dir: Path, robot: RobotSpec, walk: ScriptedWalk | None = None) -> ScriptedWalk:
    """Write a scripted walk in the bridge's topics (plus a reference topic) to ``bag_dir``."""
    w = walk or ScriptedWalk()
    msgs = _messages(JOINT_NAMES)  # only its message objects: there is no sim
    ref = JointState(name=list(JOINT_NAMES))
    cmd = JointState(name=list(JOINT_NAMES), effort=doubles(np.zeros(len(JOINT_NAMES))))
    mass = robot.total_mass_kg()
    ft = robot.foot
    leg = robot.thigh.length_m + robot.shank.length_m
    ts, big_l = w.step_period_s, w.step_length_m
    n = round(w.duration_s * w.rate_hz) + 1
    period_ns = round(1e9 / w.rate_hz)
    with InprocRecorder(bag_dir, extra_topics=(REFERENCE,)) as rec:
        for tick in range(n):
            st = sagittal_tick(w, tick)
            t, s, stance, swing, a_x, x, v, acc = st.t, st.s, st.stance, st.swing, st.a_x, st.x, st.v, st.acc
            if st.starts_step:
                w.touchdowns_s.append(t)
                w.touchdown_speeds.append(v)
            h_st = math.asin((x - a_x) / leg)
            z = ft.height_m + leg * math.cos(h_st)
            sw_x = a_x - big_l + 2 * big_l * s / ts
            sw_z = ft.height_m + 0.04 * math.sin(math.pi * s / ts)
            h_sw, k_sw = _ik(robot, sw_x - x, sw_z - z)
            q = {f"{stance}_hip": h_st, f"{stance}_knee": 0.0, f"{stance}_ankle": -h_st,
                 f"{swing}_hip": h_sw, f"{swing}_knee": k_sw, f"{swing}_ankle": -(h_sw + k_sw)}
            cop = -0.05 + 0.17 * s / ts  # centre of pressure, relative to the stance ankle
            fz, fx = mass * G, mass * acc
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
            j.position = doubles([q[nm] for nm in JOINT_NAMES])
            j.velocity = doubles(np.zeros(6))
            j.effort = doubles(np.zeros(6))
            rec.record(JOINT_STATES, j, stamp_ns)
            for f in FEET:
                m = msgs.wrench[f]
                m.header.stamp = stamp
                on = f == stance
                m.wrench.force.x, m.wrench.force.z = (fx, fz) if on else (0.0, 0.0)
                # torque about the ankle of the force at the CoP on the sole, height_m below it
                m.wrench.torque.y = (-ft.height_m * fx - cop * fz) if on else 0.0
                rec.record(FOOT_WRENCH[f], m, stamp_ns)
            o = msgs.odom
            o.header.stamp = stamp
            o.pose.pose.position.x, o.pose.pose.position.z = x, z
            o.pose.pose.orientation.w = 1.0
            o.twist.twist.linear.x = v
            rec.record(ODOM, o, stamp_ns)
            msgs.com.header.stamp = stamp
            msgs.com.point.x, msgs.com.point.z = x, z + 0.1
            rec.record(COM, msgs.com, stamp_ns)
            msgs.push.header.stamp = stamp
            rec.record(PUSH, msgs.push, stamp_ns)
            ref.header.stamp = stamp
            ref.position = doubles([q[nm] + 0.01 for nm in JOINT_NAMES])
            rec.record(REFERENCE, ref, stamp_ns)
            cmd.header.stamp = stamp
            rec.record(JOINT_COMMANDS, cmd, stamp_ns)
    w.touchdowns_s = w.touchdowns_s[1:]  # t = 0 is the start, not a touch-down
    w.touchdown_speeds = w.touchdown_speeds[1:]
    return w


def record_standing(bag_dir: Path, robot_name: str = "nusbip", duration_s: float = 1.0) -> int:
    """A physics run of the standing controller (no steps); returns the ticks recorded."""
    from mujoco_bridge.core.robot import load_robot
    from mujoco_bridge.core.sim import BipedSim
    from mujoco_bridge.core.terrain import parse_terrain
    from tfs_controller.core.standing import StandingController, StandingGains

    robot = load_robot(robot_name)
    sim = BipedSim(robot, parse_terrain("flat"))
    msgs = StateMessages(sim)
    leg = robot.thigh.length_m + robot.shank.length_m
    ctl = StandingController(StandingGains.for_robot(robot.total_mass_kg(), leg))
    n = round(duration_s * 1000)
    with InprocRecorder(bag_dir) as rec:
        for _ in range(n + 1):
            now = sim.clock_ns
            for topic, m in (*msgs.state(), *msgs.ground_truth()):
                rec.record(topic, m, now)
            s = sim.sense()
            g = sim.ground_truth()
            tau = ctl.torques(s.joint_position_rad, s.joint_velocity_rad_s, g.trunk_pitch_rad,
                              g.trunk_pitch_rate_rad_s)
            msgs.joints.effort = doubles(tau)
            cmd = JointState(name=list(JOINT_NAMES), effort=doubles(tau))
            cmd.header.stamp = to_time(now)
            rec.record(JOINT_COMMANDS, cmd, now)
            sim.step(tau)
    return n + 1

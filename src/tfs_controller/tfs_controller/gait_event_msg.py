"""/gait_events: a gait event as a named array (sensor_msgs/JointState), built and read here.

header.stamp = the event's sim time; header.frame_id = its kind ("touchdown" or
"midstance"); name/position = the six joint angles (rad), then "imu_pitch"
(rad), "stance_leg" (0 left, 1 right), "since_touchdown_s", "step_period_s"
and "landing_sole_rad" (the slope under the stance foot read when it first lay
flat after landing; NaN when unknown). Only sensed quantities: what the
controller saw at that tick.
"""

from __future__ import annotations

import math

from sensor_msgs.msg import JointState

from mujoco_bridge.core.robot import JOINT_NAMES
from mujoco_bridge.state_msgs import stamp_ns, to_time
from tfs_controller.core.supervisor import GaitEvent

EXTRA_NAMES = ("imu_pitch", "stance_leg", "since_touchdown_s", "step_period_s", "landing_sole_rad")
NAMES = (*JOINT_NAMES, *EXTRA_NAMES)


def to_msg(ev: GaitEvent) -> JointState:
    msg = JointState(name=list(NAMES))
    msg.header.stamp = to_time(round(ev.time_s * 1e9))
    msg.header.frame_id = ev.kind
    period = math.nan if ev.step_period_s is None else ev.step_period_s
    sole = math.nan if ev.landing_sole_rad is None else ev.landing_sole_rad
    msg.position = [*ev.joint_position_rad, ev.imu_pitch_rad, float(ev.stance), ev.since_touchdown_s, period, sole]
    return msg


def from_msg(msg: JointState) -> GaitEvent:
    """ValueError on a malformed event."""
    if tuple(msg.name) != NAMES or len(msg.position) != len(NAMES):
        raise ValueError(f"a gait event names {list(NAMES)}")
    if msg.header.frame_id not in ("touchdown", "midstance"):
        raise ValueError(f"unknown gait event kind {msg.header.frame_id!r}")
    p = list(msg.position)
    period, sole = p[9], p[10]
    # What the supervisor computes with: finite angles and times, a real leg; the two optional
    # values are NaN when unknown, else finite (a step period > 0).
    if not all(math.isfinite(v) for v in p[:9]):
        raise ValueError("gait event joint angles, pitch, stance and times must be finite")
    if p[7] not in (0.0, 1.0):
        raise ValueError(f"stance_leg must be 0 (left) or 1 (right), got {p[7]}")
    if p[8] < 0.0:
        raise ValueError(f"since_touchdown_s must be >= 0, got {p[8]}")
    if not (math.isnan(period) or (math.isfinite(period) and period > 0.0)):
        raise ValueError(f"step_period_s must be > 0 or NaN (unknown), got {period}")
    if math.isinf(sole):
        raise ValueError(f"landing_sole_rad must be finite or NaN (unknown), got {sole}")
    return GaitEvent(
        msg.header.frame_id,  # type: ignore[arg-type]
        stamp_ns(msg.header.stamp) * 1e-9, round(p[7]), tuple(p[:6]), p[6], p[8],
        None if math.isnan(period) else period, None if math.isnan(sole) else sole,
    )

"""/gait_events: a gait event as a named array (sensor_msgs/JointState), built and read here.

header.stamp = the event's sim time; header.frame_id = its kind ("touchdown" or
"midstance"); name/position = the six joint angles (rad), then "imu_pitch"
(rad), "stance_leg" (0 left, 1 right), "since_touchdown_s", "step_period_s"
and "landing_sole_rad" (the slope under the stance foot read when it first lay
flat after landing; NaN when unknown). A 3D robot's events add "rolling_theta_rad"
and "rolling_theta_dot_rad_s", the rolling state of 6.3.1 at a touch-down (NaN at
X = 0), which /tfs_balance_agent learns from. A planar controller with stride sensing
(its ``stride_sensing`` parameter) adds, at a touch-down, the stride agent's state (5.1.1;
``core.stride_sensing``): "theta_p_rad", "v_p_mps", "push_force_n", then the step just ended,
"step_cg_error_rms_m", "step_torque_sum_max_nm", "step_foot_rotation_rad", "step_ticks";
/tfs_stride_agent decides from them. Only sensed quantities: what the controller saw at that
tick.
"""

from __future__ import annotations

import math
from typing import Any

from sensor_msgs.msg import JointState

from mujoco_bridge.core.robot import JOINT_NAMES
from mujoco_bridge.state_msgs import stamp_ns, to_time
from tfs_controller.core.stride_state import StepSummary, StrideState
from tfs_controller.core.supervisor import GaitEvent

EXTRA_NAMES = ("imu_pitch", "stance_leg", "since_touchdown_s", "step_period_s", "landing_sole_rad")
NAMES = (*JOINT_NAMES, *EXTRA_NAMES)
NAMES_3D = (*NAMES, "rolling_theta_rad", "rolling_theta_dot_rad_s")
STRIDE_NAMES = ("theta_p_rad", "v_p_mps", "push_force_n", "step_cg_error_rms_m", "step_torque_sum_max_nm",
                "step_foot_rotation_rad", "step_ticks")
NAMES_STRIDE = (*NAMES, *STRIDE_NAMES)


def _nan_if_none(v: float | None) -> float:
    return math.nan if v is None else float(v)


def to_msg(ev: GaitEvent, is_3d: bool = False) -> JointState:
    """``is_3d``: with the two rolling-state entries (NAMES_3D); an event with a stride state: with
    its entries (NAMES_STRIDE)."""
    names = NAMES_3D if is_3d else NAMES_STRIDE if ev.stride is not None else NAMES
    msg = JointState(name=list(names))
    msg.header.stamp = to_time(round(ev.time_s * 1e9))
    msg.header.frame_id = ev.kind
    values = [*ev.joint_position_rad, ev.imu_pitch_rad, float(ev.stance), ev.since_touchdown_s,
              _nan_if_none(ev.step_period_s), _nan_if_none(ev.landing_sole_rad)]
    if is_3d:
        values += [_nan_if_none(ev.rolling_theta_rad), _nan_if_none(ev.rolling_theta_dot_rad_s)]
    elif ev.stride is not None:
        st, step = ev.stride, ev.stride.step
        values += [st.theta_p_rad, st.v_p_mps, st.push_force_n, step.e_rms_m, step.torque_sum_max_nm,
                   step.foot_rotation_rad, float(step.ticks)]
    msg.position = values
    return msg


def from_msg(msg: JointState) -> GaitEvent:
    """ValueError on a malformed event."""
    names = tuple(msg.name)
    if names not in (NAMES, NAMES_3D, NAMES_STRIDE) or len(msg.position) != len(names):
        raise ValueError(f"a gait event names {list(NAMES)} (3D: then {list(NAMES_3D[len(NAMES):])}; "
                         f"with stride sensing: then {list(STRIDE_NAMES)})")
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
    stride = _stride_state(msg.header.frame_id, p[len(NAMES):]) if names == NAMES_STRIDE else None
    rolling = p[len(NAMES):] if names == NAMES_3D else []
    if rolling and (any(math.isinf(v) for v in rolling) or math.isnan(rolling[0]) != math.isnan(rolling[1])):
        raise ValueError(f"rolling_theta_rad and rolling_theta_dot_rad_s must both be finite or both NaN, "
                         f"got {rolling}")
    theta, theta_dot = (None, None) if not rolling or math.isnan(rolling[0]) else rolling
    return GaitEvent(
        msg.header.frame_id,  # type: ignore[arg-type]
        stamp_ns(msg.header.stamp) * 1e-9, round(p[7]), tuple(p[:6]), p[6], p[8],
        None if math.isnan(period) else period, None if math.isnan(sole) else sole, theta, theta_dot, stride,
    )


def _stride_state(kind: str, v: list[float]) -> StrideState:
    """The stride entries of a touch-down (finite; the step's measures >= 0, its ticks a count)."""
    if kind != "touchdown":
        raise ValueError("only a touch-down carries the stride state")
    if not all(math.isfinite(x) for x in v):
        raise ValueError(f"the stride state {list(STRIDE_NAMES)} must be finite, got {v}")
    if min(v[3:]) < 0.0 or v[6] != round(v[6]):
        raise ValueError(f"the step's error, torque, rotation and ticks must be >= 0 (ticks whole), got {v[3:]}")
    return StrideState(v[0], v[1], v[2], StepSummary(v[3], v[4], v[5], round(v[6])))


class EventReader:
    """/gait_events as a node reads them: a malformed message is dropped, counted and logged."""

    def __init__(self, logger: Any) -> None:
        self.logger = logger
        self.rejected = 0

    def read(self, msg: JointState) -> GaitEvent | None:
        try:
            return from_msg(msg)
        except ValueError as err:
            self.rejected += 1
            self.logger.warning(f"/gait_events: dropped: {err}")
            return None

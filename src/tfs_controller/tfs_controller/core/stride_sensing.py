"""What the stride-frequency agent senses (thesis 5.1.1), computed where the sensor data is.

Per control tick: the push-force observer (``push_force``, f_t from the encoders, the IMU, the
ankle force/torque sensors and the contact switches) and the step's constraint record (the CG's
deviation from the basic pattern, the sum of the commanded joint torques, the stance foot's
rotation). At a touch-down: the agent's state (theta_P, V_P, f_t) and the summary of the step
just ended.

The in-process episode's hook (``tfs_learning.stride_runner``) and the controller node (which
puts the same values on ``/gait_events``, so ``/tfs_stride_agent`` decides from a few messages
a step instead of 1 kHz topics) run this one object. Never ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mujoco_bridge.core.robot import RobotSpec
from tfs_controller.core.push_force import PushForceObserver
from tfs_controller.core.step_length import LegGeometry, ankle_from_hip
from tfs_controller.core.stride_state import StepSummary, StrideState
from tfs_controller.core.supervisor import GaitEventDetector


@dataclass
class StepRecord:
    """Constraint measurements over one step, fed every tick."""

    e_sq_sum: float = 0.0
    ticks: int = 0
    torque_sum_max_nm: float = 0.0
    foot_pitch_abs: list[float] = field(default_factory=list)

    def add(self, e_m: float, torque_sum_nm: float, stance_foot_pitch_rad: float) -> None:
        self.e_sq_sum += e_m * e_m
        self.ticks += 1
        self.torque_sum_max_nm = max(self.torque_sum_max_nm, torque_sum_nm)
        self.foot_pitch_abs.append(abs(stance_foot_pitch_rad))

    @property
    def e_rms_m(self) -> float:
        return math.sqrt(self.e_sq_sum / self.ticks) if self.ticks else 0.0

    @property
    def foot_rotation_rad(self) -> float:
        return float(np.median(self.foot_pitch_abs)) if self.foot_pitch_abs else 0.0

    def summary(self) -> StepSummary:
        return StepSummary(self.e_rms_m, self.torque_sum_max_nm, self.foot_rotation_rad, self.ticks)


class StrideSensing:
    """``update`` every walking tick after the controller; ``touchdown`` at a touch-down."""

    def __init__(self, robot: RobotSpec) -> None:
        self.observer = PushForceObserver(robot)
        self.geo = LegGeometry(robot.thigh.length_m, robot.shank.length_m)
        self.detector = GaitEventDetector(self.geo, robot.trunk.com_offset_m)
        self.record = StepRecord()

    @property
    def force_n(self) -> float:
        return self.observer.force_n

    def update(self, q: NDArray[np.float64], qd: NDArray[np.float64], pitch: float, pitch_rate: float,
               ankle_force_n: ArrayLike, foot_loaded: ArrayLike, stance: int, q_ref: NDArray[np.float64],
               torque_sum_nm: float, dt: float) -> float:
        """One tick: the push-force estimate (N); the step's record gains the tick."""
        f = self.observer.update(q, qd, pitch, pitch_rate, ankle_force_n, foot_loaded, stance, dt)
        e = self.detector.com_x(q, stance, pitch) - self.detector.com_x(q_ref, stance, 0.0)
        self.record.add(e, torque_sum_nm, self.observer.body.foot_pitch(q, pitch, stance))
        return f

    def touchdown(self, q: NDArray[np.float64], qd: NDArray[np.float64], pitch: float, pitch_rate: float,
                  stance: int) -> StrideState:
        """The state at the touch-down of ``stance`` (after this tick's ``update``); a new step begins."""
        x = self.detector.com_x(q, stance, pitch)
        _, z = ankle_from_hip(q[3 * stance], q[3 * stance + 1], self.geo, pitch)
        # V_P from the foot at rest: at the touch-down tick that is the old stance foot, which carries
        # the weight, not the one landing (still moving, it read 0.12 m/s for a true 0.55).
        v_p = self.observer.momentum(q, qd, pitch, pitch_rate, 1 - stance) / self.observer.body.mass_kg
        state = StrideState(math.atan2(x, -float(z)), v_p, self.observer.force_n, self.record.summary())
        self.record = StepRecord()
        return state

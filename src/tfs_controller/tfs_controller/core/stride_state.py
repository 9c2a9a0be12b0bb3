"""The stride-frequency agent's sensed state at a touch-down (thesis 5.1.1), as plain values.

Made by ``stride_sensing.StrideSensing``; carried by a ``GaitEvent`` (and so by ``/gait_events``)
to ``/tfs_stride_agent``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class StepSummary:
    """A step's constraint measurements (5.1.1): what eq 5.1's reward and the failure test read."""

    e_rms_m: float = 0.0  # CG against the basic pattern's, RMS over the step
    torque_sum_max_nm: float = 0.0  # the largest sum of |joint torques| at a tick
    foot_rotation_rad: float = 0.0  # median |stance sole pitch|
    ticks: int = 0


@dataclass(frozen=True)
class StrideState:
    """The agent's state at a touch-down and the step that ended there (all sensed)."""

    theta_p_rad: float  # atan(X / H): the CG ahead of the new stance ankle over the hip's height
    v_p_mps: float  # the centre of mass's forward speed
    push_force_n: float  # the observer's f_t (N, forward +), unclassed
    step: StepSummary

"""Standing controller: hold a posture on both feet (start-up and after reset).

Joint PD to the standing posture, plus a trunk-pitch term on both hips so the
trunk stays upright in the world whatever the ankles do. Uses only encoder and
IMU readings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

JOINTS_PER_LEG = ("hip", "knee", "ankle")


@dataclass(frozen=True)
class StandingGains:
    kp_nm_rad: tuple[float, float, float]  # hip, knee, ankle
    kd_nm_s_rad: tuple[float, float, float]
    kp_pitch_nm_rad: float
    kd_pitch_nm_s_rad: float

    def __post_init__(self) -> None:
        values = (*self.kp_nm_rad, *self.kd_nm_s_rad, self.kp_pitch_nm_rad, self.kd_pitch_nm_s_rad)
        if not all(math.isfinite(v) and v >= 0.0 for v in values):
            raise ValueError(f"standing gains must be finite and non-negative, got {values}")

    @classmethod
    def for_robot(cls, total_mass_kg: float, leg_length_m: float) -> StandingGains:
        """Gains that scale with the gravity torque m g l of the whole robot.

        A joint stiffness of k m g l per radian keeps the static sag under 1/k
        rad; the damping gives a time constant near 0.05 s.
        """
        mgl = total_mass_kg * 9.81 * leg_length_m
        kp = (2.0 * mgl, 2.0 * mgl, 1.5 * mgl)
        kd = tuple(0.05 * k for k in kp)
        return cls(kp, (kd[0], kd[1], kd[2]), 1.0 * mgl, 0.05 * mgl)


class StandingController:
    """Torques for the six leg joints (left hip, knee, ankle, right hip, knee, ankle)."""

    def __init__(self, gains: StandingGains, posture_rad: NDArray[np.float64] | None = None) -> None:
        self.gains = gains
        self.posture = np.zeros(6) if posture_rad is None else np.asarray(posture_rad, dtype=np.float64)
        self._kp = np.array(gains.kp_nm_rad * 2)
        self._kd = np.array(gains.kd_nm_s_rad * 2)

    def torques(
        self,
        joint_position_rad: NDArray[np.float64],
        joint_velocity_rad_s: NDArray[np.float64],
        trunk_pitch_rad: float,
        trunk_pitch_rate_rad_s: float,
    ) -> NDArray[np.float64]:
        tau = self._kp * (self.posture - joint_position_rad) - self._kd * joint_velocity_rad_s
        # The hips hold the trunk: its reaction is what tilts the trunk back upright.
        g = self.gains
        pitch_term = g.kp_pitch_nm_rad * trunk_pitch_rad + g.kd_pitch_nm_s_rad * trunk_pitch_rate_rad_s
        tau[0] += 0.5 * pitch_term
        tau[3] += 0.5 * pitch_term
        return tau

"""Natural stride frequency of a robot from its robot file (thesis sections 4.2, 4.5).

The thesis estimates it "by making all the joints rigid and then push the
robot to fall": the time the CG of the rigid robot, falling about its stance
foot, takes to reach the step's CG magnitude. That time is set by the push:
an inverted pendulum released at rest above its pivot never falls, and the
falling time grows as ``tau ln(1 / v)`` as the push speed v shrinks (NUSBIP-I:
0.956 s at 0.035 m/s, 0.780 s at 0.07 m/s, 0.597 s at 0.14 m/s). The thesis
does not say how hard it pushed, so its method leaves the result to a free
choice.

What is used here instead has no such choice: the natural step period is
half the period of the rigid swing leg (knee straight, ankle locked)
swinging as a physical pendulum about the hip,

    T_s = (1/2) * 4 sqrt(I_hip / (m g d)) K(sin(theta_0 / 2)),

with ``I_hip`` the leg's inertia about the hip axis (links, foot and the hip
actuator's armature), ``m`` its mass, ``d`` the hip-to-leg-CoM distance,
``K`` the complete elliptic integral of the first kind and ``theta_0 =
asin(L0 / (2 l))`` the half angle the leg sweeps for a step of ``L0`` with a
leg of length ``l`` (ankle to hip). Reasons: in a step the swing leg swings
from behind to ahead of the body in one step period, and a leg swung at its
own pendulum frequency needs the least hip torque (the "natural" cadence of
passive-dynamic walkers and, to within ~10 %, of people); the stance leg's
inverted pendulum has no period of its own (above). The amplitude enters
only through K: halving or doubling ``theta_0`` moves the result by less
than 2 % for NUSBIP-I (``amplitude_sensitivity``). NUSBIP-I: 0.667 s
(omega_h 4.71 rad/s) against the thesis's 0.77 s (and its omega_h 4.36 rad/s,
0.72 s).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from tfs_pattern_gen.core.planned_motion import G, RobotLike


class _Joint(Protocol):
    @property
    def armature_kg_m2(self) -> float: ...


class RobotWithJoints(RobotLike, Protocol):
    @property
    def joints(self) -> Mapping[str, _Joint]: ...


@dataclass(frozen=True)
class NaturalFrequency:
    """Estimate and the quantities it came from."""

    omega_h_rad_s: float  # pi / T_s
    natural_step_period_s: float  # T_s, half the swing leg's pendulum period
    amplitude_rad: float  # theta_0, half the angle the leg sweeps in a step
    leg_mass_kg: float
    hip_to_com_m: float  # d
    hip_inertia_kg_m2: float  # I_hip, armature included
    small_swing_period_s: float  # 2 pi sqrt(I_hip / (m g d)), the linear pendulum's full period


def _elliptic_k(m: float) -> float:
    """Complete elliptic integral of the first kind K(m), m = k^2 < 1 (arithmetic-geometric mean)."""
    a, b = 1.0, math.sqrt(1.0 - m)
    while abs(a - b) > 1e-15:
        a, b = 0.5 * (a + b), math.sqrt(a * b)
    return math.pi / (2.0 * a)


def swing_leg(robot: RobotWithJoints) -> tuple[float, float, float]:
    """(mass kg, hip-to-CoM distance m, inertia about the hip kg m^2) of the straight rigid leg."""
    t, s, f = robot.thigh, robot.shank, robot.foot
    l1, l2 = t.length_m, s.length_m
    # Link CoMs below the hip (x forward, z down), the foot's ahead of and above its sole.
    parts = (
        (t.mass_kg, t.inertia_kg_m2, np.array([0.0, t.com_offset_m])),
        (s.mass_kg, s.inertia_kg_m2, np.array([0.0, l1 + s.com_offset_m])),
        (f.mass_kg, f.inertia_kg_m2, np.array([f.com_offset_x_m, l1 + l2 + f.height_m - f.com_height_m])),
    )
    mass = sum(m for m, _, _ in parts)
    com = sum(m * r for m, _, r in parts) / mass
    inertia = sum(i + m * float(r @ r) for m, i, r in parts) + robot.joints["hip"].armature_kg_m2
    return mass, float(np.linalg.norm(com)), inertia


def estimate_natural_frequency(robot: RobotWithJoints, step_length_m: float,
                               amplitude_scale: float = 1.0) -> NaturalFrequency:
    """The natural step period of the module docstring for a step of ``step_length_m``.

    ``amplitude_scale`` multiplies theta_0 (1: the step's own); only for the sensitivity check.
    """
    if not step_length_m > 0 or not amplitude_scale > 0:
        raise ValueError("step length and amplitude scale must be > 0")
    leg = robot.thigh.length_m + robot.shank.length_m
    theta0 = amplitude_scale * math.asin(min(0.5 * step_length_m / leg, 1.0))
    if not theta0 < math.pi:
        raise ValueError(f"swing amplitude {theta0:.3f} rad must be below pi")
    mass, d, inertia = swing_leg(robot)
    root = math.sqrt(inertia / (mass * G * d))
    period = 4.0 * root * _elliptic_k(math.sin(0.5 * theta0) ** 2)
    ts = 0.5 * period
    return NaturalFrequency(math.pi / ts, ts, theta0, mass, d, inertia, 2.0 * math.pi * root)


def amplitude_sensitivity(robot: RobotWithJoints, step_length_m: float) -> float:
    """Largest relative change of the estimate when theta_0 is halved or doubled."""
    base = estimate_natural_frequency(robot, step_length_m).natural_step_period_s
    return max(abs(estimate_natural_frequency(robot, step_length_m, k).natural_step_period_s / base - 1.0)
               for k in (0.5, 2.0))

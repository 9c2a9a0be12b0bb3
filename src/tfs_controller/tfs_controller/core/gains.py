"""Walking gains (eqs 4.3-4.4): where they come from, in SI units.

The thesis gives no gain values, only that they are *soft*: "roughly tuned to
only achieve the end body CG magnitude" (section 4.1). We therefore write each
gain as a dimensionless coefficient times the torque and time scales of the
robot, so that one set of coefficients serves robots of other sizes.

Gain rule (README-ready)
------------------------
With ``g = 9.81 m/s^2``, ``M`` the total mass, ``L = l_thigh + l_shank`` the
leg length, ``m_leg = m_thigh + m_shank + m_foot``, ``T = sqrt(L / g)`` the
pendulum time scale of the leg:

========================  ==========================================  =======================
gain                      stiffness ``kp`` (N m/rad)                  damping ``kd`` (N m s/rad)
========================  ==========================================  =======================
stance hip -> trunk pitch ``c_pitch * M g L``                         ``d_pitch * kp * T``
stance knee -> hip angle  ``c_st_knee * M g L``                       ``d_st_knee * kp * T``
stance ankle -> knee ang. ``c_st_ankle * M g L``                      ``d_st_ankle * kp * T``
swing hip                 ``c_sw_hip * m_leg g L``                    ``d_sw_hip * kp * T``
swing knee                ``c_sw_knee * (m_shank + m_foot) g l_shank``  ``d_sw_knee * kp * T``
swing ankle               ``c_sw_ankle * m_foot g l_sole``            ``d_sw_ankle * kp * T``
========================  ==========================================  =======================

(``l_sole`` = toe + heel length.) Stance gains scale with the whole robot's
gravity torque about the ankle, because the stance leg carries the robot;
swing gains with the gravity torque of the links below each joint, because
that is all a swing joint moves. ``DEFAULT_COEFFICIENTS`` are the values the
search (``python -m tfs_controller.gain_search``) found on NUSBIP-I; they
are the rule's only tuned numbers, never edited per robot.

A robot file may carry explicit gains in its ``gains:`` mapping, under the
names of ``WalkingGains`` fields (e.g. ``stance_pitch_kp_nm_rad``); each one
given replaces the derived value, the rest stay derived.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

import yaml

from mujoco_bridge.core.robot import RobotSpec

G = 9.81

COEFFICIENT_NAMES: tuple[str, ...] = (
    "c_pitch", "d_pitch",
    "c_st_knee", "d_st_knee",
    "c_st_ankle", "d_st_ankle",
    "c_sw_hip", "d_sw_hip",
    "c_sw_knee", "d_sw_knee",
    "c_sw_ankle", "d_sw_ankle",
)

RULE_FILE = Path(__file__).resolve().parent.parent / "config" / "gain_rule.yaml"

# Starting point of the search (a guess from the gravity torques); the shipped
# RULE_FILE, written by gain_search, overrides it. kp coefficients are
# fractions of the gravity torque per radian, kd ones are damping times in
# units of the pendulum time T.
_GUESS: dict[str, float] = {
    "c_pitch": 1.5, "d_pitch": 0.4,
    "c_st_knee": 1.0, "d_st_knee": 0.3,
    "c_st_ankle": 0.5, "d_st_ankle": 0.3,
    "c_sw_hip": 3.0, "d_sw_hip": 0.2,
    "c_sw_knee": 5.0, "d_sw_knee": 0.2,
    "c_sw_ankle": 10.0, "d_sw_ankle": 0.2,
}


def _load_rule() -> dict[str, float]:
    if not RULE_FILE.is_file():
        return dict(_GUESS)
    data = (yaml.safe_load(RULE_FILE.read_text(encoding="utf-8")) or {}).get("coefficients", {})
    return {**_GUESS, **{k: float(v) for k, v in data.items() if k in _GUESS}}


DEFAULT_COEFFICIENTS: dict[str, float] = _load_rule()


def check_gains(gains: Any) -> None:
    """ValueError unless every field of the gains dataclass is a finite number >= 0."""
    for f in fields(gains):
        v = getattr(gains, f.name)
        if not (isinstance(v, int | float) and math.isfinite(v) and v >= 0.0):
            raise ValueError(f"gain {f.name} must be finite and >= 0, got {v!r}")


@dataclass(frozen=True)
class WalkingGains:
    """The twelve gains of eqs 4.3 (stance) and 4.4 (swing), SI units."""

    stance_pitch_kp_nm_rad: float
    stance_pitch_kd_nm_s_rad: float
    stance_knee_kp_nm_rad: float
    stance_knee_kd_nm_s_rad: float
    stance_ankle_kp_nm_rad: float
    stance_ankle_kd_nm_s_rad: float
    swing_hip_kp_nm_rad: float
    swing_hip_kd_nm_s_rad: float
    swing_knee_kp_nm_rad: float
    swing_knee_kd_nm_s_rad: float
    swing_ankle_kp_nm_rad: float
    swing_ankle_kd_nm_s_rad: float

    def __post_init__(self) -> None:
        check_gains(self)

    def to_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}

    def to_yaml(self) -> str:
        """YAML with the units in the key names (``*_nm_rad``, ``*_nm_s_rad``)."""
        return yaml.safe_dump(self.to_dict(), sort_keys=False)

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], base: WalkingGains | None = None) -> WalkingGains:
        """Gains from a mapping; keys missing are taken from ``base`` (all required without one)."""
        names = {f.name for f in fields(cls)}
        unknown = set(data) - names
        if unknown:
            raise ValueError(f"unknown gain names {sorted(unknown)}; expected {sorted(names)}")
        merged = {**(base.to_dict() if base else {}), **{k: float(v) for k, v in data.items()}}
        missing = names - merged.keys()
        if missing:
            raise ValueError(f"missing gains {sorted(missing)}")
        return cls(**merged)

    @classmethod
    def load_yaml(cls, path: Path | str, base: WalkingGains | None = None) -> WalkingGains:
        return cls.from_mapping(yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}, base)


def scales(robot: RobotSpec) -> dict[str, float]:
    """Torque scales (N m) of each gain group and the time scale T (s) of the rule."""
    leg = robot.thigh.length_m + robot.shank.length_m
    m_leg = robot.thigh.mass_kg + robot.shank.mass_kg + robot.foot.mass_kg
    sole = robot.foot.toe_length_m + robot.foot.heel_length_m
    return {
        "stance": robot.total_mass_kg() * G * leg,
        "swing_hip": m_leg * G * leg,
        "swing_knee": (robot.shank.mass_kg + robot.foot.mass_kg) * G * robot.shank.length_m,
        "swing_ankle": robot.foot.mass_kg * G * sole,
        "time": math.sqrt(leg / G),
    }


def derive_gains(robot: RobotSpec, coefficients: Mapping[str, float] | None = None) -> WalkingGains:
    """The gain rule of the module docstring applied to ``robot``."""
    c = {**DEFAULT_COEFFICIENTS, **(coefficients or {})}
    s = scales(robot)
    t = s["time"]

    def pair(kp_coef: str, kd_coef: str, torque: float) -> tuple[float, float]:
        kp = c[kp_coef] * torque
        return kp, c[kd_coef] * kp * t

    groups = (
        ("c_pitch", "d_pitch", s["stance"]),
        ("c_st_knee", "d_st_knee", s["stance"]),
        ("c_st_ankle", "d_st_ankle", s["stance"]),
        ("c_sw_hip", "d_sw_hip", s["swing_hip"]),
        ("c_sw_knee", "d_sw_knee", s["swing_knee"]),
        ("c_sw_ankle", "d_sw_ankle", s["swing_ankle"]),
    )
    values = [v for kp, kd, torque in groups for v in pair(kp, kd, torque)]
    return WalkingGains(*values)


def gains_for_robot(robot: RobotSpec, coefficients: Mapping[str, float] | None = None) -> WalkingGains:
    """The robot file's own gains where it has them, the derived rule for the rest."""
    derived = derive_gains(robot, coefficients)
    own = {k: v for k, v in robot.gains.items() if k in {f.name for f in fields(WalkingGains)}}
    return WalkingGains.from_mapping(own, derived) if own else derived

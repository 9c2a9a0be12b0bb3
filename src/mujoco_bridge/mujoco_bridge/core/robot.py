"""Robot parameter files: loading and validation.

A robot is a YAML file (see ``robots/nusbip.yaml``). It is validated once,
here, and turned into frozen dataclasses; everything downstream trusts them.
Sign conventions (reading-notes section 1): hinge axes +y, x forward, z up;
hip positive = thigh backward, knee positive = flexion (0 = full extension,
a hard stop), foot pitch = hip + knee + ankle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from mujoco_bridge.core.data_file import read_named_yaml
from mujoco_bridge.core.errors import ConfigError

JOINT_NAMES: tuple[str, ...] = (
    "left_hip",
    "left_knee",
    "left_ankle",
    "right_hip",
    "right_knee",
    "right_ankle",
)
CONTACT_POINTS: tuple[str, ...] = (
    "left_heel_inner",
    "left_heel_outer",
    "left_toe_inner",
    "left_toe_outer",
    "right_heel_inner",
    "right_heel_outer",
    "right_toe_inner",
    "right_toe_outer",
)
FEET: tuple[str, ...] = ("left", "right")
JOINT_TYPES: tuple[str, ...] = ("hip", "knee", "ankle")
# A 3D robot (``model: 3d``) adds these per leg, after the six sagittal joints (whose names and
# order stay those of the planar model: hip pitch, knee, ankle pitch). Hip: yaw, then roll, then
# pitch (thesis 6.1: R_p = R_hz R_hx R_hy); ankle: pitch, then roll.
FRONTAL_JOINT_TYPES: tuple[str, ...] = ("hip_yaw", "hip_roll", "ankle_roll")
FRONTAL_JOINT_NAMES: tuple[str, ...] = tuple(f"{side}_{kind}" for side in FEET for kind in FRONTAL_JOINT_TYPES)
JOINT_NAMES_3D: tuple[str, ...] = JOINT_NAMES + FRONTAL_JOINT_NAMES
MODELS: tuple[str, ...] = ("planar", "3d")

ROBOTS_DIR = Path(__file__).resolve().parent.parent / "robots"

# Per-field value rule, read from dataclass field metadata: "pos" (> 0),
# "nonneg" (>= 0) or "any" (finite).
_POS = {"rule": "pos"}
_NONNEG = {"rule": "nonneg"}
_ANY = {"rule": "any"}


@dataclass(frozen=True)
class LinkSpec:
    """A rigid link of the sagittal model."""

    mass_kg: float = field(metadata=_POS)
    length_m: float = field(metadata=_POS)
    inertia_kg_m2: float = field(metadata=_POS)  # about the pitch axis through the CoM
    com_offset_m: float = field(metadata=_NONNEG)  # CoM distance from the proximal joint along the link


@dataclass(frozen=True)
class FootSpec:
    """The foot: a sole from heel to toe, the ankle ``height_m`` above it."""

    mass_kg: float = field(metadata=_POS)
    inertia_kg_m2: float = field(metadata=_POS)
    toe_length_m: float = field(metadata=_POS)  # sole length ahead of the ankle
    heel_length_m: float = field(metadata=_POS)  # sole length behind the ankle
    height_m: float = field(metadata=_POS)  # ankle axis above the sole
    width_m: float = field(metadata=_POS)  # lateral spacing of inner/outer contact points
    com_offset_x_m: float = field(metadata=_ANY)  # CoM ahead of the ankle
    com_height_m: float = field(metadata=_NONNEG)  # CoM above the sole
    contact_radius_m: float = field(metadata=_POS)  # radius of the contact spheres


@dataclass(frozen=True)
class JointSpec:
    """One joint type (same for both legs)."""

    range_rad: tuple[float, float]
    torque_limit_nm: float = field(metadata=_POS)
    damping_nm_s_rad: float = field(metadata=_NONNEG)
    armature_kg_m2: float = field(metadata=_NONNEG)


@dataclass(frozen=True)
class AxisInertia:
    """A link's inertias about its roll (x) and yaw (z) axes through its CoM (3D robots)."""

    roll_kg_m2: float = field(metadata=_POS)
    yaw_kg_m2: float = field(metadata=_POS)


FRONTAL_LINKS: tuple[str, ...] = ("trunk", "thigh", "shank", "foot")


@dataclass(frozen=True)
class FrontalSpec:
    """What a 3D robot adds: roll and yaw inertias per link (the pitch ones are the links')."""

    inertia: dict[str, AxisInertia]  # keyed by FRONTAL_LINKS
    trunk_width_m: float  # lateral size of the trunk box (visual and collision)


@dataclass(frozen=True)
class RobotSpec:
    """A validated robot: links, foot, joints keyed "hip"/"knee"/"ankle", gains."""

    name: str
    source: str
    trunk: LinkSpec
    thigh: LinkSpec
    shank: LinkSpec
    foot: FootSpec
    joints: dict[str, JointSpec]
    gains: dict[str, float]
    hip_spacing_m: float = 0.2  # lateral distance between the hip axes
    gains_source: str = ""  # where the file's gains came from (e.g. tfs fit: "rule", "search")
    model: str = "planar"  # "planar" (root slides in x, z and pitches) or "3d" (floating base)
    frontal: FrontalSpec | None = None  # 3d only

    @property
    def is_3d(self) -> bool:
        return self.model == "3d"

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The actuated joints, in the order of /joint_states and every command."""
        return JOINT_NAMES_3D if self.is_3d else JOINT_NAMES

    def joint(self, name: str) -> JointSpec:
        """``"left_knee"`` -> ``joints["knee"]``, ``"left_hip_roll"`` -> ``joints["hip_roll"]``."""
        side, _, kind = name.partition("_")
        if side not in FEET or kind not in self.joints:
            raise KeyError(name)
        return self.joints[kind]

    def torque_limits(self) -> np.ndarray:
        """Torque limits (N m) in ``joint_names`` order."""
        return np.array([self.joint(n).torque_limit_nm for n in self.joint_names])

    def total_mass_kg(self) -> float:
        """Trunk plus two legs."""
        leg = self.thigh.mass_kg + self.shank.mass_kg + self.foot.mass_kg
        return self.trunk.mass_kg + 2.0 * leg


def load_robot(name_or_path: str) -> RobotSpec:
    """Load a robot by bare name (``robots/NAME.yaml`` in this package) or by path."""
    data, source = read_named_yaml(name_or_path, ROBOTS_DIR, "robot")
    return robot_from_dict(data, source)


def robot_from_dict(data: Any, source: str) -> RobotSpec:
    """Validate a parsed robot file; raise ConfigError naming the dotted field."""
    top = _mapping(data, source, "<root>")
    model = top.get("model", "planar")
    if model not in MODELS:
        raise ConfigError(source, "model", f"must be one of {list(MODELS)}, got {model!r:.40}")
    is_3d = model == "3d"
    required = {"name", "trunk", "thigh", "shank", "foot", "joints", "hip_spacing_m"}
    if is_3d:
        required.add("frontal")
    _check_keys(top, required, {"gains", "gains_source", "model"}, source, "")
    name = top["name"]
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(source, "name", "must be a non-empty string")
    links = {k: _numeric_dataclass(LinkSpec, top[k], source, k) for k in ("trunk", "thigh", "shank")}
    foot = _numeric_dataclass(FootSpec, top["foot"], source, "foot")
    joints_raw = _mapping(top["joints"], source, "joints")
    joint_types = JOINT_TYPES + (FRONTAL_JOINT_TYPES if is_3d else ())
    _check_keys(joints_raw, set(joint_types), set(), source, "joints")
    joints = {k: _joint(joints_raw[k], source, f"joints.{k}") for k in joint_types}
    frontal = _frontal(top["frontal"], source) if is_3d else None
    gains = _gains(top.get("gains"), source)
    gains_source = top.get("gains_source", "")
    if not isinstance(gains_source, str):
        raise ConfigError(source, "gains_source", f"must be a string, got {gains_source!r}")
    spec = RobotSpec(
        name=name,
        source=source,
        trunk=links["trunk"],
        thigh=links["thigh"],
        shank=links["shank"],
        foot=foot,
        joints=joints,
        gains=gains,
        gains_source=gains_source,
        hip_spacing_m=_number(top["hip_spacing_m"], source, "hip_spacing_m", "pos"),
        model=model,
        frontal=frontal,
    )
    _check_geometry(spec)
    return spec


def _mapping(value: Any, source: str, path: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ConfigError(source, path, f"must be a mapping, got {type(value).__name__}")
    return value


def _check_keys(
    data: dict[str, Any], required: set[str], optional: set[str], source: str, prefix: str
) -> None:
    def dotted(key: object) -> str:
        return f"{prefix}.{key}" if prefix else str(key)

    for key in sorted(required - data.keys()):
        raise ConfigError(source, dotted(key), "missing")
    for key in sorted(data.keys() - required - optional, key=str):
        expected = sorted(required | optional)
        raise ConfigError(source, dotted(key), f"unknown field (expected one of {expected})")


def _number(value: Any, source: str, path: str, rule: str) -> float:
    # bool is an int subclass; a YAML `yes` is almost certainly a typo here.
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(source, path, f"must be a number, got {value!r:.80}")
    try:
        out = float(value)
    except OverflowError:  # a whole number beyond any float
        out = math.inf
    if not math.isfinite(out):
        raise ConfigError(source, path, f"must be finite, got {out}")
    if rule == "pos" and out <= 0.0:
        raise ConfigError(source, path, f"must be > 0, got {out}")
    if rule == "nonneg" and out < 0.0:
        raise ConfigError(source, path, f"must be >= 0, got {out}")
    return out


def _numeric_dataclass(cls: type, value: Any, source: str, path: str) -> Any:
    data = _mapping(value, source, path)
    specs = fields(cls)
    _check_keys(data, {f.name for f in specs}, set(), source, path)
    kwargs = {f.name: _number(data[f.name], source, f"{path}.{f.name}", f.metadata["rule"]) for f in specs}
    return cls(**kwargs)


def _joint(value: Any, source: str, path: str) -> JointSpec:
    data = _mapping(value, source, path)
    names = {f.name for f in fields(JointSpec)}
    _check_keys(data, names, set(), source, path)
    rng = data["range_rad"]
    if not isinstance(rng, list | tuple) or len(rng) != 2:
        raise ConfigError(source, f"{path}.range_rad", f"must be [low, high], got {rng!r}")
    low = _number(rng[0], source, f"{path}.range_rad[0]", "any")
    high = _number(rng[1], source, f"{path}.range_rad[1]", "any")
    if not low < high:
        raise ConfigError(source, f"{path}.range_rad", f"low must be < high, got [{low}, {high}]")
    # The knee's lower limit is the full-extension hard stop: without it the
    # stance knee buckles (found by a probe), and the patterns assume knee >= 0.
    if path.endswith(".knee") and low != 0.0:
        reason = f"knee range must start at 0 (full extension), got {low}"
        raise ConfigError(source, f"{path}.range_rad", reason)
    rules: dict[str, str] = {f.name: f.metadata.get("rule", "any") for f in fields(JointSpec)}
    nums = {k: _number(data[k], source, f"{path}.{k}", rules[k]) for k in names - {"range_rad"}}
    return JointSpec(range_rad=(low, high), **nums)


def _frontal(value: Any, source: str) -> FrontalSpec:
    data = _mapping(value, source, "frontal")
    _check_keys(data, {"inertia", "trunk_width_m"}, set(), source, "frontal")
    raw = _mapping(data["inertia"], source, "frontal.inertia")
    _check_keys(raw, set(FRONTAL_LINKS), set(), source, "frontal.inertia")
    inertia = {k: _numeric_dataclass(AxisInertia, raw[k], source, f"frontal.inertia.{k}") for k in FRONTAL_LINKS}
    width = _number(data["trunk_width_m"], source, "frontal.trunk_width_m", "pos")
    return FrontalSpec(inertia=inertia, trunk_width_m=width)


def _gains(value: Any, source: str) -> dict[str, float]:
    if value is None:
        return {}
    data = _mapping(value, source, "gains")
    out = {}
    for key, val in data.items():
        if not isinstance(key, str):
            raise ConfigError(source, f"gains.{key}", "gain names must be strings")
        out[key] = _number(val, source, f"gains.{key}", "any")
    return out


def _check_geometry(spec: RobotSpec) -> None:
    """Cross-field checks: CoMs inside their links, contact spheres fit the foot."""
    src = spec.source
    for name in ("trunk", "thigh", "shank"):
        link: LinkSpec = getattr(spec, name)
        if link.com_offset_m > link.length_m:
            raise ConfigError(src, f"{name}.com_offset_m", f"beyond the link length {link.length_m}")
    if spec.frontal is not None:
        # MuJoCo refuses a body whose principal inertias break the triangle inequality.
        for name, axes in spec.frontal.inertia.items():
            link = getattr(spec, name)
            roll, pitch, yaw = axes.roll_kg_m2, link.inertia_kg_m2, axes.yaw_kg_m2
            if max(roll, pitch, yaw) > 1.0001 * (roll + pitch + yaw - max(roll, pitch, yaw)):
                raise ConfigError(src, f"frontal.inertia.{name}", f"roll {roll:g}, pitch {pitch:g} and yaw {yaw:g} "
                                  "kg m^2 break the triangle inequality (each at most the sum of the others)")
    foot = spec.foot
    if not -foot.heel_length_m <= foot.com_offset_x_m <= foot.toe_length_m:
        raise ConfigError(src, "foot.com_offset_x_m", "must lie between the heel and the toe")
    if foot.com_height_m > foot.height_m:
        raise ConfigError(src, "foot.com_height_m", f"above the ankle height {foot.height_m}")
    if foot.contact_radius_m >= min(foot.height_m, foot.heel_length_m, foot.toe_length_m, foot.width_m / 2):
        raise ConfigError(src, "foot.contact_radius_m", "too large for the foot")
    sole = foot.toe_length_m + foot.heel_length_m
    if sole < 4.0 * foot.contact_radius_m:
        raise ConfigError(src, "foot.toe_length_m", f"the sole (toe + heel, {sole:g} m) is shorter than the ankle's "
                          f"footprint, its heel and toe contact spheres (4 x contact_radius_m = "
                          f"{4 * foot.contact_radius_m:g} m)")
    # Standing (every leg joint at 0: legs straight, soles flat) must be a pose the joints can take.
    for kind, joint in spec.joints.items():
        low, high = joint.range_rad
        if not low <= 0.0 <= high:
            raise ConfigError(src, f"joints.{kind}.range_rad",
                              f"[{low:g}, {high:g}] excludes standing (0 rad: legs straight, soles flat)")

"""The robot as ROS tools see it: a URDF and the /tf tree of its links.

``build_urdf`` writes the robot file as URDF with primitive geometry (no
meshes): the links and joints of ``core.mjcf`` (trunk; thigh, shank and foot
per leg; hip, knee and ankle hinges about +y), the same joint origins, masses,
CoMs and inertias. ``link_transforms`` is what robot_state_publisher would
compute from it: each link's pose in its parent's frame for the given joint
positions, plus the trunk's pose in ``world`` (the ground truth odometry).
``TfEncoder`` writes those as a tf2_msgs/msg/TFMessage in CDR without a
tf2_msgs package (none is installed here): the frame names never change, so
the payload is a fixed layout whose stamps and float64s are written over.
"""

from __future__ import annotations

import math
import struct
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.core.mjcf import LINK_RADIUS_M, TRUNK_HALF_SIZE_M, standing_hip_height
from mujoco_bridge.core.robot import FEET, RobotSpec

WORLD_FRAME = "world"  # /ground_truth/odom's header.frame_id
ROOT_LINK = "trunk"  # /ground_truth/odom's child_frame_id
# The robot file has no joint speed limit; URDF requires one, so a bound no joint reaches.
URDF_VELOCITY_LIMIT_RAD_S = 100.0


@dataclass(frozen=True)
class UrdfJoint:
    """A revolute joint about +y: ``child``'s frame is ``origin_m`` in ``parent``'s, turned by q."""

    name: str
    parent: str
    child: str
    origin_m: tuple[float, float, float]


def kinematic_tree(robot: RobotSpec) -> tuple[UrdfJoint, ...]:
    """The leg joints in body-tree order (as core.mjcf places the bodies)."""
    joints: list[UrdfJoint] = []
    for side in FEET:
        lateral = 0.5 * robot.hip_spacing_m * (1.0 if side == "left" else -1.0)
        joints += [
            UrdfJoint(f"{side}_hip", ROOT_LINK, f"{side}_thigh", (0.0, lateral, 0.0)),
            UrdfJoint(f"{side}_knee", f"{side}_thigh", f"{side}_shank", (0.0, 0.0, -robot.thigh.length_m)),
            UrdfJoint(f"{side}_ankle", f"{side}_shank", f"{side}_foot", (0.0, 0.0, -robot.shank.length_m)),
        ]
    return tuple(joints)


def link_names(robot: RobotSpec) -> tuple[str, ...]:
    """Every link: the root, then each joint's child."""
    return (ROOT_LINK, *(j.child for j in kinematic_tree(robot)))


def _f(*values: float) -> str:
    return " ".join(f"{v + 0.0:.9g}" for v in values)


def _link(robot_el: ET.Element, name: str, mass: float, com: tuple[float, float, float], pitch_inertia: float,
          geometry: tuple[str, dict[str, str]], geom_xyz: tuple[float, float, float], material: str) -> None:
    link = ET.SubElement(robot_el, "link", name=name)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_f(*com), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=_f(mass))
    # As core.mjcf: only the pitch inertia enters the planar dynamics; x/z satisfy the triangle inequality.
    ET.SubElement(inertial, "inertia", ixx=_f(pitch_inertia), ixy="0", ixz="0", iyy=_f(pitch_inertia), iyz="0",
                  izz=_f(0.5 * pitch_inertia))
    for kind in ("visual", "collision"):
        el = ET.SubElement(link, kind)
        ET.SubElement(el, "origin", xyz=_f(*geom_xyz), rpy="0 0 0")
        shape, attrs = geometry
        ET.SubElement(ET.SubElement(el, "geometry"), shape, attrs)
        if kind == "visual":
            ET.SubElement(el, "material", name=material)


def build_urdf(robot: RobotSpec) -> str:
    """URDF text of ``robot`` (primitive geometry; the ``<mujoco>`` element keeps MuJoCo from fusing the
    joint-less root link into the world when it compiles the file)."""
    root = ET.Element("robot", name=robot.name)
    mj = ET.SubElement(root, "mujoco")
    ET.SubElement(mj, "compiler", fusestatic="false", discardvisual="true", balanceinertia="false")
    colours = {"trunk": "0.55 0.6 0.7 1", "left_leg": "0.8 0.45 0.25 1", "right_leg": "0.3 0.55 0.8 1",
               "foot": "0.25 0.25 0.25 1"}
    for name, rgba in colours.items():
        ET.SubElement(ET.SubElement(root, "material", name=name), "color", rgba=rgba)
    t = robot.trunk
    _link(root, ROOT_LINK, t.mass_kg, (0.0, 0.0, t.com_offset_m), t.inertia_kg_m2,
          ("box", {"size": _f(2 * TRUNK_HALF_SIZE_M[0], 2 * TRUNK_HALF_SIZE_M[1], t.length_m)}),
          (0.0, 0.0, 0.5 * t.length_m), "trunk")
    foot = robot.foot
    sole_thickness = min(0.02, foot.height_m)
    for j in kinematic_tree(robot):
        side, _, kind = j.name.partition("_")
        if kind == "ankle":
            _link(root, j.child, foot.mass_kg, (foot.com_offset_x_m, 0.0, foot.com_height_m - foot.height_m),
                  foot.inertia_kg_m2,
                  ("box", {"size": _f(foot.toe_length_m + foot.heel_length_m, foot.width_m, sole_thickness)}),
                  (0.5 * (foot.toe_length_m - foot.heel_length_m), 0.0, -foot.height_m + 0.5 * sole_thickness),
                  "foot")
        else:
            seg = robot.thigh if kind == "hip" else robot.shank
            radius = LINK_RADIUS_M if kind == "hip" else 0.9 * LINK_RADIUS_M
            _link(root, j.child, seg.mass_kg, (0.0, 0.0, -seg.com_offset_m), seg.inertia_kg_m2,
                  ("cylinder", {"radius": _f(radius), "length": _f(seg.length_m)}),
                  (0.0, 0.0, -0.5 * seg.length_m), f"{side}_leg")
        spec = robot.joint(j.name)
        joint = ET.SubElement(root, "joint", name=j.name, type="revolute")
        ET.SubElement(joint, "parent", link=j.parent)
        ET.SubElement(joint, "child", link=j.child)
        ET.SubElement(joint, "origin", xyz=_f(*j.origin_m), rpy="0 0 0")
        ET.SubElement(joint, "axis", xyz="0 1 0")
        ET.SubElement(joint, "limit", lower=_f(spec.range_rad[0]), upper=_f(spec.range_rad[1]),
                      effort=_f(spec.torque_limit_nm), velocity=_f(URDF_VELOCITY_LIMIT_RAD_S))
        ET.SubElement(joint, "dynamics", damping=_f(spec.damping_nm_s_rad))
    ET.indent(root, space="  ")
    origin = robot.source.replace("--", "- -")
    return (f'<?xml version="1.0"?>\n<!-- Generated by mujoco_bridge.core.robot_description from {origin}; '
            f"standing hip height {standing_hip_height(robot):.4g} m. -->\n"
            + ET.tostring(root, encoding="unicode") + "\n")


@dataclass
class LinkTransforms:
    """One TF tree: frame i is ``children[i]`` in ``parents[i]``; quaternions x, y, z, w."""

    parents: tuple[str, ...]
    children: tuple[str, ...]
    translation_m: NDArray[np.float64]  # (n, 3)
    rotation_xyzw: NDArray[np.float64]  # (n, 4)


class TfTree:
    """robot_state_publisher for the planar biped: joint positions + trunk pose -> every link's transform."""

    def __init__(self, robot: RobotSpec) -> None:
        self.joints = kinematic_tree(robot)
        self.parents = (WORLD_FRAME, *(j.parent for j in self.joints))
        self.children = (ROOT_LINK, *(j.child for j in self.joints))
        n = len(self.children)
        self._t = np.zeros((n, 3))
        self._q = np.zeros((n, 4))
        self._t[1:] = [j.origin_m for j in self.joints]

    def transforms(self, joint_position_rad: Mapping[str, float], trunk_position_m: Sequence[float],
                   trunk_rotation_xyzw: Sequence[float]) -> LinkTransforms:
        """The tree for one instant; every joint of the tree must be in ``joint_position_rad``."""
        self._t[0] = trunk_position_m
        self._q[0] = trunk_rotation_xyzw
        for i, j in enumerate(self.joints, start=1):
            half = 0.5 * float(joint_position_rad[j.name])
            self._q[i] = (0.0, math.sin(half), 0.0, math.cos(half))  # a turn about +y
        return LinkTransforms(self.parents, self.children, self._t.copy(), self._q.copy())


def _cdr_string(buf: bytearray, text: str) -> None:
    while len(buf) % 4:
        buf.append(0)
    data = text.encode() + b"\0"
    buf += struct.pack("<I", len(data)) + data


class TfEncoder:
    """tf2_msgs/msg/TFMessage (a geometry_msgs/TransformStamped[]) in little-endian CDR for fixed frames.

    Offsets count from the end of the 4-byte encapsulation header, as CDR aligns."""

    _STAMP = struct.Struct("<iI")
    _POSE = struct.Struct("<7d")

    def __init__(self, parents: Sequence[str], children: Sequence[str]) -> None:
        body = bytearray(struct.pack("<I", len(children)))
        self._stamp_at: list[int] = []
        self._pose_at: list[int] = []
        for parent, child in zip(parents, children, strict=True):
            while len(body) % 4:
                body.append(0)
            self._stamp_at.append(4 + len(body))
            body += bytes(8)  # header.stamp: sec, nanosec
            _cdr_string(body, parent)  # header.frame_id
            _cdr_string(body, child)  # child_frame_id
            while len(body) % 8:
                body.append(0)
            self._pose_at.append(4 + len(body))
            body += bytes(56)  # translation x y z, rotation x y z w
        self._template = bytes(b"\x00\x01\x00\x00" + body)  # CDR_LE encapsulation

    def encode(self, stamp_ns: int, tf: LinkTransforms) -> bytes:
        buf = bytearray(self._template)
        sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
        poses = np.concatenate([tf.translation_m, tf.rotation_xyzw], axis=1)
        for i, (s_at, p_at) in enumerate(zip(self._stamp_at, self._pose_at, strict=True)):
            self._STAMP.pack_into(buf, s_at, sec, nanosec)
            self._POSE.pack_into(buf, p_at, *poses[i])
        return bytes(buf)


def cdr_string_message(text: str) -> bytes:
    """std_msgs/msg/String in little-endian CDR."""
    data = text.encode() + b"\0"
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(data)) + data

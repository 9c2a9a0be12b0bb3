"""The robot as ROS tools see it: a URDF and the /tf tree of its links.

``build_urdf`` writes the robot file as URDF with primitive geometry (no
meshes): the links and joints of ``core.mjcf`` (trunk; thigh, shank and foot
per leg; hip, knee and ankle hinges about +y), the same joint origins, masses,
CoMs and inertias. A 3D robot adds hip yaw (z) and roll (x) before the hip
pitch and ankle roll (x) after the ankle pitch: MuJoCo stacks several hinges in
one body, URDF needs a link per joint, so the hinges between two MJCF bodies get
massless links (``{side}_hip_yaw_link``, ``{side}_hip_roll_link``,
``{side}_ankle_link``). The floating base is not a URDF joint: as for the planar
model, ``world -> trunk`` on /tf is the ground truth odometry (its full
quaternion). ``TfTree`` is what robot_state_publisher would compute from the
URDF: each link's pose in its parent's frame for the given joint positions,
plus the trunk's pose in ``world``.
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

from mujoco_bridge.bag.rows import cdr_stamps
from mujoco_bridge.core.mjcf import LINK_RADIUS_M, TRUNK_HALF_SIZE_M, _link_radius, standing_hip_height
from mujoco_bridge.core.robot import FEET, RobotSpec

WORLD_FRAME = "world"  # /ground_truth/odom's header.frame_id
ROOT_LINK = "trunk"  # /ground_truth/odom's child_frame_id
# The robot file has no joint speed limit; URDF requires one, so a bound no joint reaches.
URDF_VELOCITY_LIMIT_RAD_S = 100.0
JOINT_LINK_SUFFIX = "_link"  # the massless links between two hinges of one MJCF body (3D only)
AXES = ("x", "y", "z")
# MuJoCo refuses a massless link that moves; these bounds (compiler options) let it load the 3D
# URDF, and are far below any real link's mass and inertia, which they leave as they are.
URDF_BOUND_MASS_KG = 1e-9
URDF_BOUND_INERTIA_KG_M2 = 1e-12


@dataclass(frozen=True)
class UrdfJoint:
    """A revolute joint: ``child``'s frame is ``origin_m`` in ``parent``'s, turned by q about ``axis``."""

    name: str
    parent: str
    child: str
    origin_m: tuple[float, float, float]
    axis: str = "y"  # one of AXES, in the parent's (= the child's at q = 0) frame


def kinematic_tree(robot: RobotSpec) -> tuple[UrdfJoint, ...]:
    """The leg joints in body-tree order (as core.mjcf places the bodies and their hinges)."""
    joints: list[UrdfJoint] = []
    for side in FEET:
        lateral = 0.5 * robot.hip_spacing_m * (1.0 if side == "left" else -1.0)
        thigh, shank, foot = f"{side}_thigh", f"{side}_shank", f"{side}_foot"
        hip_origin = (0.0, lateral, 0.0)
        knee_origin = (0.0, 0.0, -robot.thigh.length_m)
        ankle_origin = (0.0, 0.0, -robot.shank.length_m)
        if not robot.is_3d:
            joints += [
                UrdfJoint(f"{side}_hip", ROOT_LINK, thigh, hip_origin),
                UrdfJoint(f"{side}_knee", thigh, shank, knee_origin),
                UrdfJoint(f"{side}_ankle", shank, foot, ankle_origin),
            ]
            continue
        # core.mjcf's order within a body: hip yaw, roll, pitch (thesis 6.1, R_hz R_hx R_hy); ankle pitch, roll.
        yaw_link, roll_link, ankle_link = (f"{side}_{k}{JOINT_LINK_SUFFIX}" for k in ("hip_yaw", "hip_roll", "ankle"))
        zero = (0.0, 0.0, 0.0)
        joints += [
            UrdfJoint(f"{side}_hip_yaw", ROOT_LINK, yaw_link, hip_origin, "z"),
            UrdfJoint(f"{side}_hip_roll", yaw_link, roll_link, zero, "x"),
            UrdfJoint(f"{side}_hip", roll_link, thigh, zero),
            UrdfJoint(f"{side}_knee", thigh, shank, knee_origin),
            UrdfJoint(f"{side}_ankle", shank, ankle_link, ankle_origin),
            UrdfJoint(f"{side}_ankle_roll", ankle_link, foot, zero, "x"),
        ]
    return tuple(joints)


def link_names(robot: RobotSpec) -> tuple[str, ...]:
    """Every link (every /tf child frame): the root, then each joint's child."""
    return (ROOT_LINK, *(j.child for j in kinematic_tree(robot)))


def body_names(robot: RobotSpec) -> tuple[str, ...]:
    """The links with mass, which are core.mjcf's bodies, in its order (planar: every link)."""
    return tuple(n for n in link_names(robot) if not n.endswith(JOINT_LINK_SUFFIX))


def _f(*values: float) -> str:
    return " ".join(f"{v + 0.0:.9g}" for v in values)


def _inertia_xyz(robot: RobotSpec, link: str, pitch: float) -> tuple[float, float, float]:
    """Principal inertias about x, y, z, as core.mjcf sets them."""
    if robot.frontal is None:
        # Only the pitch inertia enters the planar dynamics; x/z satisfy the triangle inequality.
        return pitch, pitch, 0.5 * pitch
    axes = robot.frontal.inertia[link]
    return axes.roll_kg_m2, pitch, axes.yaw_kg_m2


def _link(robot_el: ET.Element, name: str, mass: float, com: tuple[float, float, float],
          inertia: tuple[float, float, float], geometry: tuple[str, dict[str, str]],
          geom_xyz: tuple[float, float, float], material: str) -> None:
    link = ET.SubElement(robot_el, "link", name=name)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_f(*com), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=_f(mass))
    ET.SubElement(inertial, "inertia", ixx=_f(inertia[0]), ixy="0", ixz="0", iyy=_f(inertia[1]), iyz="0",
                  izz=_f(inertia[2]))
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
    bounds = {"boundmass": _f(URDF_BOUND_MASS_KG), "boundinertia": _f(URDF_BOUND_INERTIA_KG_M2)} if robot.is_3d else {}
    ET.SubElement(mj, "compiler", {"fusestatic": "false", "discardvisual": "true", "balanceinertia": "false", **bounds})
    colours = {"trunk": "0.55 0.6 0.7 1", "left_leg": "0.8 0.45 0.25 1", "right_leg": "0.3 0.55 0.8 1",
               "foot": "0.25 0.25 0.25 1"}
    for name, rgba in colours.items():
        ET.SubElement(ET.SubElement(root, "material", name=name), "color", rgba=rgba)
    t = robot.trunk
    half_size = TRUNK_HALF_SIZE_M
    if robot.frontal is not None:  # as core.mjcf sizes the 3D trunk
        half_width = 0.5 * robot.frontal.trunk_width_m
        half_size = (min(TRUNK_HALF_SIZE_M[0], half_width), half_width)
    _link(root, ROOT_LINK, t.mass_kg, (0.0, 0.0, t.com_offset_m), _inertia_xyz(robot, "trunk", t.inertia_kg_m2),
          ("box", {"size": _f(2 * half_size[0], 2 * half_size[1], t.length_m)}),
          (0.0, 0.0, 0.5 * t.length_m), "trunk")
    foot = robot.foot
    sole_thickness = min(0.02, foot.height_m)
    link_radius = _link_radius(robot) if robot.is_3d else LINK_RADIUS_M
    for j in kinematic_tree(robot):
        side, _, link = j.child.partition("_")
        if link == "foot":
            _link(root, j.child, foot.mass_kg, (foot.com_offset_x_m, 0.0, foot.com_height_m - foot.height_m),
                  _inertia_xyz(robot, "foot", foot.inertia_kg_m2),
                  ("box", {"size": _f(foot.toe_length_m + foot.heel_length_m, foot.width_m, sole_thickness)}),
                  (0.5 * (foot.toe_length_m - foot.heel_length_m), 0.0, -foot.height_m + 0.5 * sole_thickness),
                  "foot")
        elif link in ("thigh", "shank"):
            seg = robot.thigh if link == "thigh" else robot.shank
            radius = link_radius if link == "thigh" else 0.9 * link_radius
            _link(root, j.child, seg.mass_kg, (0.0, 0.0, -seg.com_offset_m),
                  _inertia_xyz(robot, link, seg.inertia_kg_m2),
                  ("cylinder", {"radius": _f(radius), "length": _f(seg.length_m)}),
                  (0.0, 0.0, -0.5 * seg.length_m), f"{side}_leg")
        else:  # between two hinges of one MJCF body: a frame, no mass and no shape
            ET.SubElement(root, "link", name=j.child)
        spec = robot.joint(j.name)
        joint = ET.SubElement(root, "joint", name=j.name, type="revolute")
        ET.SubElement(joint, "parent", link=j.parent)
        ET.SubElement(joint, "child", link=j.child)
        ET.SubElement(joint, "origin", xyz=_f(*j.origin_m), rpy="0 0 0")
        ET.SubElement(joint, "axis", xyz=_f(*(float(a == j.axis) for a in AXES)))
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
    """robot_state_publisher for the biped: joint positions + trunk pose -> every link's transform."""

    def __init__(self, robot: RobotSpec) -> None:
        self.joints = kinematic_tree(robot)
        self.parents = (WORLD_FRAME, *(j.parent for j in self.joints))
        self.children = (ROOT_LINK, *(j.child for j in self.joints))
        n = len(self.children)
        self._t = np.zeros((n, 3))
        self._q = np.zeros((n, 4))
        self._t[1:] = [j.origin_m for j in self.joints]
        self._axis = [AXES.index(j.axis) for j in self.joints]

    def transforms(self, joint_position_rad: Mapping[str, float], trunk_position_m: Sequence[float],
                   trunk_rotation_xyzw: Sequence[float]) -> LinkTransforms:
        """The tree for one instant; every joint of the tree must be in ``joint_position_rad``."""
        self._t[0] = trunk_position_m
        self._q[0] = trunk_rotation_xyzw
        for i, (j, axis) in enumerate(zip(self.joints, self._axis, strict=True), start=1):
            half = 0.5 * float(joint_position_rad[j.name])
            # A turn about the joint's axis; the other components set to 0.0 (not 0.0 * sin, which
            # can be -0.0 and would change the bytes of a planar bag's /tf).
            self._q[i] = 0.0
            self._q[i, axis] = math.sin(half)
            self._q[i, 3] = math.cos(half)
        return LinkTransforms(self.parents, self.children, self._t.copy(), self._q.copy())

    def transforms_block(self, joint_position_rad: NDArray[np.float64], trunk_position_m: NDArray[np.float64],
                         trunk_rotation_xyzw: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``transforms`` for m instants at once: joint positions (m, joints) in ``self.joints``
        order, the trunk's (m, 3) and (m, 4); translations (m, frames, 3), rotations (m, frames, 4)."""
        m = len(joint_position_rad)
        t = np.broadcast_to(self._t, (m, *self._t.shape)).copy()
        t[:, 0] = trunk_position_m
        q = np.zeros((m, *self._q.shape))
        q[:, 0] = trunk_rotation_xyzw
        half = 0.5 * joint_position_rad
        for i, axis in enumerate(self._axis, start=1):
            q[:, i, axis] = np.sin(half[:, i - 1])
            q[:, i, 3] = np.cos(half[:, i - 1])
        return t, q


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


    def encode_block(self, stamps_ns: NDArray[np.int64], translation_m: NDArray[np.float64],
                     rotation_xyzw: NDArray[np.float64]) -> list[bytes]:
        """``encode`` of m trees (``TfTree.transforms_block``'s arrays) at once."""
        m = len(stamps_ns)
        out = np.tile(np.frombuffer(self._template, np.uint8), (m, 1))
        stamp_bytes = cdr_stamps(stamps_ns).view(np.uint8)
        poses = np.ascontiguousarray(np.concatenate([translation_m, rotation_xyzw], axis=2), "<f8")
        pose_bytes = poses.view(np.uint8).reshape(m, -1, 56)
        for i, (s_at, p_at) in enumerate(zip(self._stamp_at, self._pose_at, strict=True)):
            out[:, s_at : s_at + 8] = stamp_bytes
            out[:, p_at : p_at + 56] = pose_bytes[:, i]
        return [row.tobytes() for row in out]


def cdr_string_message(text: str) -> bytes:
    """std_msgs/msg/String in little-endian CDR."""
    data = text.encode() + b"\0"
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(data)) + data

"""MJCF generation: a planar (sagittal) or 3D biped on a terrain, menagerie style.

Planar (``model: planar``) generalised coordinates (qpos, 9 numbers, body-tree order):
``root_x, root_z, root_pitch`` then the leg joints in JOINT_NAMES order.
``root_x``/``root_z`` are the world x/z of the hip axis (the trunk frame's
origin; the slide joints' ``ref`` makes qpos equal to the world coordinate),
``root_pitch`` is the trunk pitch, positive = leaning forward (+y axis).

3D (``model: 3d``): a free joint ``root`` (qpos: hip-centre position, then the trunk's
quaternion w, x, y, z; qvel: world linear velocity, then body-frame angular velocity),
then per leg, in body-tree order, hip_yaw (z), hip_roll (x), hip (pitch, y), knee, ankle
(pitch), ankle_roll (x): the hip's three hinges share the thigh body and the ankle's two
the foot body, so they are applied in that order (thesis 6.1: R_p = R_hz R_hx R_hy).
``joint_qpos_order`` gives the order; read and write joints by name, not position.

Collision bits (contype / conaffinity; two geoms collide when
``contype_a & conaffinity_b or contype_b & conaffinity_a``):

- ground geoms:               contype 1, conaffinity 2
- robot collision geoms:      contype 2, conaffinity 1 (trunk, thighs, shanks,
  and the 8 contact spheres)
- visual-only geoms:          contype 0, conaffinity 0 (foot boxes, decorations)

so the robot touches the ground but never itself (left and right legs
included), and ground pieces never touch each other. A contact whose robot
geom is not one of CONTACT_POINTS therefore means a fall.
"""

from __future__ import annotations

import copy
import math
import xml.etree.ElementTree as ET
from functools import lru_cache

import mujoco
import numpy as np

from mujoco_bridge.core.robot import CONTACT_POINTS, FEET, RobotSpec
from mujoco_bridge.core.terrain import Terrain

# Contact parameters, shared by ground and robot geoms (MuJoCo averages solref/
# solimp and takes the max friction, so equal values make the pair exact).
FRICTION = "1.0 0.005 0.0001"  # sliding ~1.0 (rubber sole on floor); small torsional/rolling
# MuJoCo's defaults (20 ms, critically damped; impedance 0.9-0.95 over 1 mm):
# well tried, stable at any timestep up to a few ms, and a standing 25-36 kg
# robot sinks only ~0.3 mm (the penetration is mass-independent, ~ g * timeconst^2;
# the tests check it stays under 1.5 mm).
SOLREF = "0.02 1"
SOLIMP = "0.9 0.95 0.001 0.5 2"

GROUND_BITS = (1, 2)  # (contype, conaffinity)
ROBOT_BITS = (2, 1)

GROUND_EXTENT_M = 50.0  # how far the first/last profile boxes reach beyond the breakpoints
GROUND_HALF_THICKNESS_M = 0.5
GROUND_HALF_WIDTH_M = 2.0
LINK_RADIUS_M = 0.035  # capsule radius of thighs and shanks
TRUNK_HALF_SIZE_M = (0.07, 0.12)  # trunk box half depth (x) and half width (y)

JOINT_AXIS = "0 1 0"
FRONTAL_AXES = {"hip_yaw": "0 0 1", "hip_roll": "1 0 0", "ankle_roll": "1 0 0"}
ROOT_QPOS_3D, ROOT_QVEL_3D = 7, 6  # the free joint's share of qpos and qvel


def _f(*values: float) -> str:
    return " ".join(f"{v + 0.0:.9g}" for v in values)  # + 0.0 turns -0.0 into 0


def _diag_inertia(robot: RobotSpec, link: str, pitch: float) -> str:
    if robot.frontal is None:
        # Only rotation about y exists in the planar model, so the x/z inertias never
        # enter the dynamics; they only have to satisfy MuJoCo's triangle inequality.
        return _f(pitch, pitch, 0.5 * pitch)
    axes = robot.frontal.inertia[link]
    return _f(axes.roll_kg_m2, pitch, axes.yaw_kg_m2)


def joint_qpos_order(robot: RobotSpec) -> tuple[str, ...]:
    """The leg joints in qpos (body-tree) order, after the root's coordinates."""
    if not robot.is_3d:
        return robot.joint_names
    per_leg = ("hip_yaw", "hip_roll", "hip", "knee", "ankle", "ankle_roll")
    return tuple(f"{side}_{kind}" for side in FEET for kind in per_leg)


def root_size(robot: RobotSpec) -> tuple[int, int]:
    """How many qpos and qvel entries the root joint(s) take before the leg joints."""
    return (ROOT_QPOS_3D, ROOT_QVEL_3D) if robot.is_3d else (3, 3)


def _quat_y(angle: float) -> str:
    """Quaternion of a rotation by ``angle`` about +y."""
    return _f(math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0)


def standing_hip_height(robot: RobotSpec) -> float:
    """Hip axis height above flat ground with straight legs and flat feet."""
    return robot.foot.height_m + robot.thigh.length_m + robot.shank.length_m


def home_qpos(robot: RobotSpec, terrain: Terrain, x_m: float = 0.0) -> np.ndarray:
    """Standing pose: trunk upright, legs straight (knee on its stop), both soles flat.

    The point of the sole below the ankle is on the ground at ``x_m`` (both feet,
    side by side), with the sole parallel to the local slope there. Since
    MuJoCo's +y pitch turns the toe down, an uphill slope s needs foot pitch
    hip + knee + ankle = -s. Near a profile breakpoint only the slope at
    ``x_m`` is used, so place the feet within one segment.
    """
    slope = terrain.slope_at(x_m)
    ground_z = terrain.height_at(x_m)
    # The ankle sits height_m above the sole along the sole's normal (-sin s, cos s).
    ankle_x = x_m - robot.foot.height_m * math.sin(slope)
    ankle_z = ground_z + robot.foot.height_m * math.cos(slope)
    leg = robot.thigh.length_m + robot.shank.length_m
    n_root, _ = root_size(robot)
    order = joint_qpos_order(robot)
    qpos = np.zeros(n_root + len(order))
    if robot.is_3d:
        qpos[0:3] = (ankle_x, 0.0, ankle_z + leg)
        qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
    else:
        qpos[0] = ankle_x
        qpos[1] = ankle_z + leg
        qpos[2] = 0.0
    for i, name in enumerate(order):
        if name.endswith("_ankle"):
            qpos[n_root + i] = -slope
    return qpos


def _add_assets(root: ET.Element) -> None:
    asset = ET.SubElement(root, "asset")
    ET.SubElement(
        asset,
        "texture",
        name="skybox",
        type="skybox",
        builtin="gradient",
        rgb1="0.3 0.5 0.7",
        rgb2="0 0 0",
        width="512",
        height="3072",
    )
    ET.SubElement(
        asset,
        "texture",
        name="grid",
        type="2d",
        builtin="checker",
        mark="edge",
        rgb1="0.2 0.3 0.4",
        rgb2="0.1 0.2 0.3",
        markrgb="0.8 0.8 0.8",
        width="300",
        height="300",
    )
    ET.SubElement(
        asset, "material", name="floor", texture="grid", texuniform="true", texrepeat="5 5", reflectance="0.2"
    )
    ET.SubElement(asset, "material", name="trunk", rgba="0.55 0.6 0.7 1")
    ET.SubElement(asset, "material", name="left_leg", rgba="0.8 0.45 0.25 1")
    ET.SubElement(asset, "material", name="right_leg", rgba="0.3 0.55 0.8 1")
    ET.SubElement(asset, "material", name="foot", rgba="0.25 0.25 0.25 1")
    ET.SubElement(asset, "material", name="contact", rgba="0.9 0.9 0.2 1")


def _add_defaults(root: ET.Element, robot: RobotSpec) -> None:
    default = ET.SubElement(root, "default")
    bot = ET.SubElement(default, "default", {"class": "robot"})
    ET.SubElement(bot, "joint", type="hinge", axis=JOINT_AXIS, limited="true")
    ET.SubElement(bot, "motor", ctrllimited="true", gear="1")
    ET.SubElement(
        bot,
        "geom",
        contype=str(ROBOT_BITS[0]),
        conaffinity=str(ROBOT_BITS[1]),
        friction=FRICTION,
        solref=SOLREF,
        solimp=SOLIMP,
        condim="3",
    )
    ET.SubElement(bot, "site", group="4", rgba="1 0 0 0.3")
    visual = ET.SubElement(bot, "default", {"class": "visual"})
    ET.SubElement(visual, "geom", contype="0", conaffinity="0", group="2", density="0")
    contact = ET.SubElement(bot, "default", {"class": "contact_point"})
    radius = robot.foot.contact_radius_m
    ET.SubElement(contact, "geom", type="sphere", size=_f(radius), material="contact", group="3")
    # The touch site must enclose the contact point, which lies ~radius below the
    # sphere centre (plus half the penetration): twice the radius is ample.
    ET.SubElement(contact, "site", type="sphere", size=_f(2.0 * radius))
    ground = ET.SubElement(default, "default", {"class": "ground"})
    ET.SubElement(
        ground,
        "geom",
        contype=str(GROUND_BITS[0]),
        conaffinity=str(GROUND_BITS[1]),
        friction=FRICTION,
        solref=SOLREF,
        solimp=SOLIMP,
        condim="3",
        material="floor",
    )


def _add_ground(world: ET.Element, terrain: Terrain) -> None:
    vertices = terrain.vertices()
    if len(vertices) == 1:
        # flat / slope: one infinite plane through the origin.
        slope = terrain.breakpoints[0][1]
        ET.SubElement(
            world,
            "geom",
            {"class": "ground"},
            name="ground",
            type="plane",
            pos="0 0 0",
            quat=_quat_y(-slope),
            size="0 0 0.05",
        )
        return
    xs = [x for x, _ in vertices]
    starts = [xs[0] - GROUND_EXTENT_M, *xs[1:]]
    ends = [*xs[1:], xs[-1] + GROUND_EXTENT_M]
    slopes = [s for _, s in terrain.breakpoints]
    for i, (a, b) in enumerate(zip(starts, ends, strict=True)):
        slope = slopes[i]
        # Box top face spans (a, h(a)) -> (b, h(b)), so neighbouring tops share the
        # breakpoint edge and the surface is continuous. Box ends are square to the
        # top, so under a valley corner (slope increasing) they would leave a wedge
        # gap; there both boxes run on under their neighbour's surface to close it.
        # (Under a crest they overlap anyway, and running on would poke out.)
        ext_a = _valley_overlap(slopes[i - 1], slope) if i > 0 else 0.0
        ext_b = _valley_overlap(slope, slopes[i + 1]) if i + 1 < len(slopes) else 0.0
        ux, uz = math.cos(slope), math.sin(slope)
        ax, az = a - ext_a * ux, terrain.height_at(a) - ext_a * uz
        bx, bz = b + ext_b * ux, terrain.height_at(b) + ext_b * uz
        half_len = 0.5 * math.hypot(bx - ax, bz - az)
        normal = (-math.sin(slope), math.cos(slope))
        cx = 0.5 * (ax + bx) - GROUND_HALF_THICKNESS_M * normal[0]
        cz = 0.5 * (az + bz) - GROUND_HALF_THICKNESS_M * normal[1]
        ET.SubElement(
            world,
            "geom",
            {"class": "ground"},
            name=f"ground_{i}",
            type="box",
            pos=_f(cx, 0.0, cz),
            quat=_quat_y(-slope),
            size=_f(half_len, GROUND_HALF_WIDTH_M, GROUND_HALF_THICKNESS_M),
        )


def _valley_overlap(slope_before: float, slope_after: float) -> float:
    """How far a box runs past a corner to fill the wedge under a valley (0 at a crest)."""
    bend = slope_after - slope_before
    if bend <= 0.0:
        return 0.0
    # The two square ends diverge by `bend`: at depth d the neighbour's end face is
    # d sin(bend) past this box's, so running on by thickness * sin(bend) covers it.
    return 2.0 * GROUND_HALF_THICKNESS_M * math.sin(bend) + 0.01


def _inertial(parent: ET.Element, robot: RobotSpec, link: str, mass: float, pos: tuple[float, float, float],
              pitch: float) -> None:
    ET.SubElement(parent, "inertial", pos=_f(*pos), mass=_f(mass), diaginertia=_diag_inertia(robot, link, pitch))


def _joint(parent: ET.Element, robot: RobotSpec, name: str) -> None:
    spec = robot.joint(name)
    kind = name.partition("_")[2]
    attrib = {"name": name, "range": _f(*spec.range_rad), "damping": _f(spec.damping_nm_s_rad),
              "armature": _f(spec.armature_kg_m2)}
    if kind in FRONTAL_AXES:
        attrib["axis"] = FRONTAL_AXES[kind]
    ET.SubElement(parent, "joint", attrib)


def _link_radius(robot: RobotSpec) -> float:
    # 3D: a small robot's shank capsule must clear the ground when the foot rolls (HOAP's ankle
    # is 35 mm above the sole). Planar models keep the radius their figures were measured with.
    if robot.is_3d:
        return min(LINK_RADIUS_M, 0.45 * robot.foot.height_m, 0.2 * robot.hip_spacing_m)
    return LINK_RADIUS_M


def _add_leg(trunk: ET.Element, robot: RobotSpec, side: str) -> None:
    lateral = 0.5 * robot.hip_spacing_m * (1.0 if side == "left" else -1.0)
    material = f"{side}_leg"
    thigh, shank, foot = robot.thigh, robot.shank, robot.foot

    radius = _link_radius(robot)
    thigh_b = ET.SubElement(trunk, "body", name=f"{side}_thigh", pos=_f(0.0, lateral, 0.0))
    _inertial(thigh_b, robot, "thigh", thigh.mass_kg, (0.0, 0.0, -thigh.com_offset_m), thigh.inertia_kg_m2)
    if robot.is_3d:
        _joint(thigh_b, robot, f"{side}_hip_yaw")
        _joint(thigh_b, robot, f"{side}_hip_roll")
    _joint(thigh_b, robot, f"{side}_hip")
    ET.SubElement(
        thigh_b,
        "geom",
        name=f"{side}_thigh",
        type="capsule",
        size=_f(radius),
        fromto=_f(0, 0, 0, 0, 0, -thigh.length_m),
        material=material,
    )

    shank_b = ET.SubElement(thigh_b, "body", name=f"{side}_shank", pos=_f(0.0, 0.0, -thigh.length_m))
    _inertial(shank_b, robot, "shank", shank.mass_kg, (0.0, 0.0, -shank.com_offset_m), shank.inertia_kg_m2)
    _joint(shank_b, robot, f"{side}_knee")
    ET.SubElement(
        shank_b,
        "geom",
        name=f"{side}_shank",
        type="capsule",
        size=_f(0.9 * radius),
        fromto=_f(0, 0, 0, 0, 0, -shank.length_m),
        material=material,
    )

    foot_b = ET.SubElement(shank_b, "body", name=f"{side}_foot", pos=_f(0.0, 0.0, -shank.length_m))
    _inertial(
        foot_b,
        robot,
        "foot",
        foot.mass_kg,
        (foot.com_offset_x_m, 0.0, foot.com_height_m - foot.height_m),
        foot.inertia_kg_m2,
    )
    _joint(foot_b, robot, f"{side}_ankle")
    if robot.is_3d:
        _joint(foot_b, robot, f"{side}_ankle_roll")
    # A 6-axis force/torque sensor between shank and foot, on the ankle axis (foot frame).
    ET.SubElement(foot_b, "site", name=f"{side}_ankle_ft", type="sphere", size="0.01", rgba="0 0 0 0")
    sole_thickness = min(0.02, foot.height_m)
    ET.SubElement(
        foot_b,
        "geom",
        {"class": "visual"},
        name=f"{side}_foot",
        type="box",
        material="foot",
        pos=_f(0.5 * (foot.toe_length_m - foot.heel_length_m), 0.0, -foot.height_m + 0.5 * sole_thickness),
        size=_f(0.5 * (foot.toe_length_m + foot.heel_length_m), 0.5 * foot.width_m, 0.5 * sole_thickness),
    )
    ET.SubElement(
        foot_b,
        "geom",
        {"class": "visual"},
        name=f"{side}_ankle_link",
        type="box",
        material="foot",
        pos=_f(0.0, 0.0, -0.5 * foot.height_m),
        size=_f(min(0.03, radius), min(0.03, radius), 0.5 * foot.height_m),
    )
    # Inner = towards the body's midline (y = 0).
    inward = -1.0 if side == "left" else 1.0
    z = -foot.height_m + foot.contact_radius_m  # sphere bottom on the sole plane
    for point in CONTACT_POINTS:
        if not point.startswith(side + "_"):
            continue
        x = foot.toe_length_m if "_toe_" in point else -foot.heel_length_m
        y = 0.5 * foot.width_m * (inward if point.endswith("_inner") else -inward)
        ET.SubElement(foot_b, "geom", {"class": "contact_point"}, name=point, pos=_f(x, y, z))
        ET.SubElement(foot_b, "site", {"class": "contact_point"}, name=point, pos=_f(x, y, z))


def build_mjcf(robot: RobotSpec, terrain: Terrain, timestep_s: float = 0.0005) -> str:
    """The MJCF text of ``robot`` standing on ``terrain``."""
    root = ET.Element("mujoco", model=f"{robot.name}_{terrain.name}")
    ET.SubElement(root, "compiler", angle="radian", autolimits="true", inertiafromgeom="false")
    ET.SubElement(root, "option", timestep=_f(timestep_s), integrator="implicitfast")
    visual = ET.SubElement(root, "visual")
    ET.SubElement(visual, "headlight", diffuse="0.6 0.6 0.6", ambient="0.3 0.3 0.3", specular="0 0 0")
    ET.SubElement(visual, "global", azimuth="90", elevation="-15")
    hip_z = standing_hip_height(robot)
    ET.SubElement(root, "statistic", center=_f(0, 0, 0.5 * hip_z), extent=_f(2.0 * hip_z))
    _add_assets(root)
    _add_defaults(root, robot)

    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", name="sun", pos="0 0 5", dir="0 0 -1", directional="true")
    _add_ground(world, terrain)

    trunk_l = robot.trunk
    bot = ET.SubElement(world, "body", {"childclass": "robot"}, name="trunk", pos=_f(0.0, 0.0, hip_z))
    ET.SubElement(bot, "light", name="spotlight", mode="trackcom", pos="0 -3 3", dir="0 1 -1")
    # 3D robots: the cameras at four robot heights (HOAP-I is 0.48 m tall), planar ones as measured.
    cam = min(3.0, 4.0 * (hip_z + trunk_l.length_m)) if robot.is_3d else 3.0
    ET.SubElement(bot, "camera", name="side", mode="trackcom", pos=_f(0, -cam, 0.0), xyaxes="1 0 0 0 0 1")
    if robot.is_3d:
        ET.SubElement(bot, "camera", name="front", mode="trackcom", pos=_f(cam, 0.0, 0.0), xyaxes="0 1 0 0 0 1")
    _inertial(bot, robot, "trunk", trunk_l.mass_kg, (0.0, 0.0, trunk_l.com_offset_m), trunk_l.inertia_kg_m2)
    half_size = TRUNK_HALF_SIZE_M
    if robot.is_3d:
        assert robot.frontal is not None
        ET.SubElement(bot, "freejoint", name="root")
        half_width = 0.5 * robot.frontal.trunk_width_m
        half_size = (min(TRUNK_HALF_SIZE_M[0], half_width), half_width)
    else:
        # ref = the body's height, so qpos root_z is the hip's world height (qpos0 = standing).
        ET.SubElement(bot, "joint", name="root_x", type="slide", axis="1 0 0", limited="false")
        ET.SubElement(bot, "joint", name="root_z", type="slide", axis="0 0 1", limited="false", ref=_f(hip_z))
        ET.SubElement(bot, "joint", name="root_pitch", type="hinge", axis=JOINT_AXIS, limited="false")
    ET.SubElement(
        bot,
        "geom",
        name="trunk",
        type="box",
        material="trunk",
        pos=_f(0.0, 0.0, 0.5 * trunk_l.length_m),
        size=_f(*half_size, 0.5 * trunk_l.length_m),
    )
    # IMU at the trunk CoM: the accelerometer then reads the trunk's CoM acceleration.
    ET.SubElement(
        bot, "site", name="imu", type="box", size="0.02 0.02 0.01", pos=_f(0.0, 0.0, trunk_l.com_offset_m)
    )
    for side in FEET:
        _add_leg(bot, robot, side)

    joint_names = robot.joint_names
    actuator = ET.SubElement(root, "actuator")
    for name in joint_names:
        limit = robot.joint(name).torque_limit_nm
        ET.SubElement(
            actuator, "motor", {"class": "robot"}, name=name, joint=name, ctrlrange=_f(-limit, limit)
        )

    sensor = ET.SubElement(root, "sensor")
    ET.SubElement(sensor, "framequat", name="imu_quat", objtype="site", objname="imu")
    ET.SubElement(sensor, "gyro", name="imu_gyro", site="imu")
    ET.SubElement(sensor, "accelerometer", name="imu_accel", site="imu")
    ET.SubElement(sensor, "subtreecom", name="whole_body_com", body="trunk")
    for name in joint_names:
        ET.SubElement(sensor, "jointpos", name=f"{name}_pos", joint=name)
    for name in joint_names:
        ET.SubElement(sensor, "jointvel", name=f"{name}_vel", joint=name)
    for point in CONTACT_POINTS:
        ET.SubElement(sensor, "touch", name=f"{point}_touch", site=point)
    for side in FEET:
        ET.SubElement(sensor, "force", name=f"{side}_ankle_force", site=f"{side}_ankle_ft")
        ET.SubElement(sensor, "torque", name=f"{side}_ankle_torque", site=f"{side}_ankle_ft")

    keyframe = ET.SubElement(root, "keyframe")
    ET.SubElement(
        keyframe,
        "key",
        name="home",
        qpos=_f(*home_qpos(robot, terrain, 0.0)),
        ctrl=_f(*np.zeros(len(joint_names))),
    )

    ET.indent(root, space="  ")
    # "--" may not appear inside an XML comment.
    origin = f"{robot.source}, terrain {terrain.spec}".replace("--", "- -")
    header = f"<!-- Generated by mujoco_bridge.core.mjcf from {origin}. -->\n"
    return header + ET.tostring(root, encoding="unicode") + "\n"


def build_model(robot: RobotSpec, terrain: Terrain, timestep_s: float = 0.0005) -> mujoco.MjModel:
    """Compile :func:`build_mjcf` into an MjModel: a copy of the one compiled for the same MJCF
    before in this process (compiling took about 25 ms an episode; a copy is one memory copy, and
    the caller may change its copy)."""
    return copy.copy(_compiled(build_mjcf(robot, terrain, timestep_s)))


@lru_cache(maxsize=16)
def _compiled(xml: str) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(xml)


__all__ = ["build_mjcf", "build_model", "home_qpos", "joint_qpos_order", "root_size", "standing_hip_height"]

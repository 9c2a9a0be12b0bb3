"""Robot parameter files and the generated MuJoCo model."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.mjcf import GROUND_BITS, ROBOT_BITS, build_mjcf, build_model, home_qpos
from mujoco_bridge.core.robot import (
    CONTACT_POINTS,
    FEET,
    JOINT_NAMES,
    ROBOTS_DIR,
    FootSpec,
    LinkSpec,
    RobotSpec,
    load_robot,
    robot_from_dict,
)
from mujoco_bridge.core.terrain import Terrain, parse_terrain

NUSBIP_YAML = ROBOTS_DIR / "nusbip.yaml"
TERRAINS = ["flat", "slope:10", "slope:-10", "profile:0@0,10@2,5@4,15@6"]
KP, KD = 300.0, 20.0  # standing PD, only to keep the trunk up while settling


@pytest.fixture(scope="module")
def robot() -> RobotSpec:
    return load_robot("nusbip")


def _settle(model: mujoco.MjModel, data: mujoco.MjData, robot: RobotSpec, seconds: float) -> None:
    """Hold the home joint angles with a clipped PD for ``seconds``."""
    target = data.qpos[3:].copy()
    limits = robot.torque_limits()
    for _ in range(int(seconds / model.opt.timestep)):
        torque = KP * (target - data.qpos[3:]) - KD * data.qvel[3:]
        data.ctrl[:] = np.clip(torque, -limits, limits)
        mujoco.mj_step(model, data)


def _warnings(data: mujoco.MjData) -> list[int]:
    return [int(data.warning[i].number) for i in range(len(data.warning))]


def _touch(data: mujoco.MjData) -> np.ndarray:
    return np.array([data.sensor(f"{p}_touch").data[0] for p in CONTACT_POINTS])


# --- the parameter file ------------------------------------------------------------------------


def test_nusbip_matches_thesis_table_4_1(robot: RobotSpec) -> None:
    assert robot.name == "nusbip" and robot.source == str(NUSBIP_YAML)
    assert (robot.trunk.mass_kg, robot.trunk.length_m, robot.trunk.inertia_kg_m2) == (12.0, 0.5, 0.97)
    assert (robot.thigh.mass_kg, robot.thigh.length_m, robot.thigh.inertia_kg_m2) == (6.0, 0.3, 0.04546)
    assert (robot.shank.mass_kg, robot.shank.length_m, robot.shank.inertia_kg_m2) == (5.0, 0.3, 0.038)
    assert (robot.foot.mass_kg, robot.foot.inertia_kg_m2) == (1.0, 0.03012)
    assert (robot.foot.toe_length_m, robot.foot.heel_length_m) == (0.15, 0.10)
    assert robot.total_mass_kg() == pytest.approx(36.0)
    legs = robot.foot.height_m + robot.thigh.length_m + robot.shank.length_m
    standing_trunk_cg = legs + robot.trunk.com_offset_m
    assert standing_trunk_cg == pytest.approx(0.925)
    assert robot.joint("left_knee") is robot.joints["knee"]
    assert robot.joint("right_knee").range_rad[0] == 0.0
    limits = robot.torque_limits()
    assert limits.shape == (6,)
    assert list(limits) == [robot.joint(n).torque_limit_nm for n in JOINT_NAMES]
    assert robot.gains == {}
    with pytest.raises(KeyError):
        robot.joint("left_elbow")


def test_gains_are_kept(tmp_path: Path) -> None:
    data = yaml.safe_load(NUSBIP_YAML.read_text())
    data["gains"] = {"stance_hip_kp": 120.0, "swing_kd": 3}
    spec = robot_from_dict(data, "mem")
    assert spec.gains == {"stance_hip_kp": 120.0, "swing_kd": 3.0}


def _write(tmp_path: Path, data: object, text: str | None = None) -> Path:
    path = tmp_path / "robot.yaml"
    path.write_text(text if text is not None else yaml.safe_dump(data))
    return path


def _set(data: dict, dotted: str, value: object) -> None:
    *parents, leaf = dotted.split(".")
    for key in parents:
        data = data[key]
    if value is _DELETE:
        del data[leaf]
    else:
        data[leaf] = value


_DELETE = object()


@pytest.mark.parametrize(
    ("dotted", "value", "field", "reason"),
    [
        ("thigh.mass_kg", _DELETE, "thigh.mass_kg", "missing"),
        ("shank.mass_kg", -5.0, "shank.mass_kg", "> 0"),
        ("trunk.inertia_kg_m2", float("nan"), "trunk.inertia_kg_m2", "finite"),
        ("foot.toe_length_m", float("inf"), "foot.toe_length_m", "finite"),
        ("thigh.colour", "red", "thigh.colour", "unknown"),
        ("trunk.length_m", "half a metre", "trunk.length_m", "number"),
        ("foot.width_m", True, "foot.width_m", "number"),
        ("joints.hip.torque_limit_nm", 0.0, "joints.hip.torque_limit_nm", "> 0"),
        ("joints.knee.range_rad", [-0.1, 2.0], "joints.knee.range_rad", "full extension"),
        ("joints.ankle.range_rad", [0.5, -0.5], "joints.ankle.range_rad", "low"),
        ("joints.ankle.range_rad", [0.5], "joints.ankle.range_rad", "[low, high]"),
        ("joints.wrist", {}, "joints.wrist", "unknown"),
        ("gains", {"kp": "high"}, "gains.kp", "number"),
        ("hip_spacing_m", _DELETE, "hip_spacing_m", "missing"),
        ("thigh.com_offset_m", 0.5, "thigh.com_offset_m", "length"),
    ],
)
def test_malformed_file_names_file_and_field(
    tmp_path: Path, dotted: str, value: object, field: str, reason: str
) -> None:
    data = yaml.safe_load(NUSBIP_YAML.read_text())
    _set(data, dotted, value)
    path = _write(tmp_path, data)
    with pytest.raises(ConfigError) as info:
        load_robot(str(path))
    err = info.value
    assert (err.source, err.field) == (str(path), field)
    assert str(err).startswith(f"{path}: {field}: ") and reason in err.reason
    assert "\n" not in str(err)


def test_nan_written_in_yaml(tmp_path: Path) -> None:
    text = NUSBIP_YAML.read_text().replace("mass_kg: 6.0", "mass_kg: .nan")
    path = _write(tmp_path, None, text)
    with pytest.raises(ConfigError, match=r"robot\.yaml: thigh\.mass_kg: must be finite"):
        load_robot(str(path))


def test_missing_file_and_bad_yaml(tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    with pytest.raises(ConfigError, match=r"nope\.yaml: <file>: "):
        load_robot(str(missing))
    with pytest.raises(ConfigError, match="no robot named 'nobot'"):
        load_robot("nobot")
    bad = _write(tmp_path, None, "trunk: [1, 2\nthigh: {")
    with pytest.raises(ConfigError) as info:
        load_robot(str(bad))
    assert info.value.field == "<yaml>" and "\n" not in str(info.value)
    empty = _write(tmp_path, None, "")
    with pytest.raises(ConfigError, match="<root>: must be a mapping"):
        load_robot(str(empty))


# --- the model ---------------------------------------------------------------------------------


@pytest.mark.parametrize("spec", TERRAINS)
def test_model_compiles_and_names_exist(robot: RobotSpec, spec: str) -> None:
    terrain = parse_terrain(spec)
    model = build_model(robot, terrain)
    assert model.nq == 9 and model.nv == 9 and model.nu == 6
    obj = mujoco.mjtObj
    names = {
        obj.mjOBJ_BODY: ["trunk"] + [f"{f}_{b}" for f in FEET for b in ("thigh", "shank", "foot")],
        obj.mjOBJ_JOINT: ["root_x", "root_z", "root_pitch", *JOINT_NAMES],
        obj.mjOBJ_ACTUATOR: list(JOINT_NAMES),
        obj.mjOBJ_SITE: ["imu", *CONTACT_POINTS],
        obj.mjOBJ_GEOM: list(CONTACT_POINTS),
        obj.mjOBJ_SENSOR: ["imu_quat", "imu_gyro", "imu_accel", "whole_body_com"]
        + [f"{j}_{k}" for j in JOINT_NAMES for k in ("pos", "vel")]
        + [f"{p}_touch" for p in CONTACT_POINTS],
        obj.mjOBJ_KEY: ["home"],
    }
    n_ground = len(terrain.breakpoints)
    names[obj.mjOBJ_GEOM] += ["ground"] if n_ground == 1 else [f"ground_{i}" for i in range(n_ground)]
    for kind, items in names.items():
        for name in items:
            assert mujoco.mj_name2id(model, kind, name) >= 0, (kind, name)
    for name in JOINT_NAMES:
        act = model.actuator(name)
        limit = robot.joint(name).torque_limit_nm
        assert act.ctrllimited[0] == 1 and list(act.ctrlrange) == [-limit, limit]
        jnt = model.joint(name)
        assert jnt.limited[0] == 1 and tuple(jnt.range) == robot.joint(name).range_rad
        assert list(jnt.axis) == [0.0, 1.0, 0.0]
    xml = build_mjcf(robot, terrain)
    assert 'integrator="implicitfast"' in xml and 'angle="radian"' in xml
    assert model.opt.timestep == 0.0005


def test_inertials_come_from_yaml(robot: RobotSpec) -> None:
    model = build_model(robot, parse_terrain("flat"))
    links: list[tuple[str, LinkSpec | FootSpec]] = [
        ("trunk", robot.trunk),
        ("left_thigh", robot.thigh),
        ("right_shank", robot.shank),
        ("left_foot", robot.foot),
    ]
    for body, link in links:
        assert model.body(body).mass[0] == pytest.approx(link.mass_kg)
        assert model.body(body).inertia[1] == pytest.approx(link.inertia_kg_m2)
    assert model.body("left_thigh").ipos[2] == pytest.approx(-robot.thigh.com_offset_m)


def test_collision_bits(robot: RobotSpec) -> None:
    """Robot geoms collide with ground only; the foot touches only at its 4 points."""
    model = build_model(robot, parse_terrain("profile:0@0,10@2"))
    colliding = []
    for g in range(model.ngeom):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g)
        bits = (int(model.geom_contype[g]), int(model.geom_conaffinity[g]))
        if name.startswith("ground"):
            assert bits == GROUND_BITS
        elif bits != (0, 0):
            assert bits == ROBOT_BITS
            colliding.append(name)
    feet = {"left_foot", "right_foot"}
    foot_geoms = [n for n in colliding if model.body(model.geom(n).bodyid[0]).name in feet]
    assert sorted(foot_geoms) == sorted(CONTACT_POINTS)
    assert {"trunk", "left_thigh", "right_shank"} <= set(colliding)
    ct, ca = ROBOT_BITS
    assert not (ct & ca)  # robot-robot pairs never collide


def test_joint_sign_conventions(robot: RobotSpec) -> None:
    """Foot below hip at x = -(l1 sin h + l2 sin(h+k)); foot pitch = hip + knee + ankle."""
    model = build_model(robot, parse_terrain("flat"))
    data = mujoco.MjData(model)
    h, k, a = 0.3, 0.5, -0.2
    data.qpos[:] = home_qpos(robot, parse_terrain("flat"))
    data.qpos[3:6] = (h, k, a)
    mujoco.mj_kinematics(model, data)
    hip = data.xpos[model.body("left_thigh").id]
    ankle = data.xpos[model.body("left_foot").id]
    l1, l2 = robot.thigh.length_m, robot.shank.length_m
    assert ankle[0] - hip[0] == pytest.approx(-(l1 * math.sin(h) + l2 * math.sin(h + k)))
    assert ankle[2] - hip[2] == pytest.approx(-(l1 * math.cos(h) + l2 * math.cos(h + k)))
    foot_x_axis = data.xmat[model.body("left_foot").id].reshape(3, 3)[:, 0]
    # MuJoCo +y pitch p turns x into (cos p, 0, -sin p).
    assert math.atan2(-foot_x_axis[2], foot_x_axis[0]) == pytest.approx(h + k + a)


@pytest.mark.parametrize("spec", TERRAINS)
def test_random_torques_no_warnings(robot: RobotSpec, spec: str) -> None:
    model = build_model(robot, parse_terrain(spec))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    rng = np.random.default_rng(7)
    limits = robot.torque_limits()
    for step in range(int(1.0 / model.opt.timestep)):
        if step % 20 == 0:  # new torques every 10 ms
            data.ctrl[:] = rng.uniform(-limits, limits)
        mujoco.mj_step(model, data)
    assert _warnings(data) == [0] * len(data.warning)
    assert np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()
    assert np.isfinite(data.sensordata).all()


@pytest.mark.parametrize("spec", TERRAINS)
def test_home_keyframe_stands_on_all_contact_points(robot: RobotSpec, spec: str) -> None:
    terrain = parse_terrain(spec)
    model = build_model(robot, terrain)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    _settle(model, data, robot, 0.3)
    assert (_touch(data) > 0).all(), _touch(data)
    for i in range(data.ncon):
        con = data.contact[i]
        names = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in con.geom}
        assert names & set(CONTACT_POINTS), names  # only the feet's points touch
        assert -con.dist < 1.5e-3  # penetration about a millimetre at most
    trunk_com_z = data.xipos[model.body("trunk").id][2]
    # On a slope the ankle is height_m above the sole along the normal: slightly lower.
    expected = 0.925 - robot.foot.height_m * (1 - math.cos(terrain.slope_at(0.0)))
    assert trunk_com_z == pytest.approx(expected, abs=1.5e-3)
    assert _warnings(data) == [0] * len(data.warning)


PROFILE = "profile:0@0,10@2,5@4,15@6"


@pytest.mark.parametrize(
    ("spec", "x"), [("slope:10", 2.0), ("slope:-10", -1.5), (PROFILE, 3.0), (PROFILE, 7.2)]
)
def test_home_qpos_elsewhere_puts_soles_on_the_ground(robot: RobotSpec, spec: str, x: float) -> None:
    terrain = parse_terrain(spec)
    model = build_model(robot, terrain)
    data = mujoco.MjData(model)
    data.qpos[:] = home_qpos(robot, terrain, x)
    mujoco.mj_kinematics(model, data)
    for point in CONTACT_POINTS:
        cx, _, cz = data.geom_xpos[model.geom(point).id]
        slope = terrain.slope_at(cx)
        distance = (cz - terrain.height_at(cx)) * math.cos(slope)  # perpendicular to the local plane
        assert distance == pytest.approx(robot.foot.contact_radius_m, abs=1e-9), point


def test_modified_copy_loads_and_simulates(tmp_path: Path) -> None:
    data = yaml.safe_load(NUSBIP_YAML.read_text())
    data["name"] = "bigbip"
    data["trunk"].update(mass_kg=20.0, length_m=0.6, com_offset_m=0.3, inertia_kg_m2=1.2)
    data["thigh"].update(mass_kg=4.0, length_m=0.4, com_offset_m=0.18)
    data["shank"].update(mass_kg=3.0, length_m=0.35)
    data["foot"].update(height_m=0.06, toe_length_m=0.2, width_m=0.12)
    data["hip_spacing_m"] = 0.3
    path = _write(tmp_path, data)
    robot = load_robot(str(path))
    assert robot.name == "bigbip" and robot.source == str(path)
    model = build_model(robot, parse_terrain("slope:5"))
    sim = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, sim, 0)
    _settle(model, sim, robot, 0.3)
    assert (_touch(sim) > 0).all()
    expected = 0.06 * math.cos(math.radians(5)) + 0.4 + 0.35 + 0.3
    assert sim.xipos[model.body("trunk").id][2] == pytest.approx(expected, abs=1.5e-3)
    assert _warnings(sim) == [0] * len(sim.warning)


def test_terrain_type_is_used(robot: RobotSpec) -> None:
    # Terrain instances built directly (not parsed) work too.
    terrain = Terrain(spec="profile:manual", breakpoints=((0.0, 0.0), (1.0, 0.1)))
    assert build_model(robot, terrain).ngeom > 0

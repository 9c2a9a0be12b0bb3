"""The simulated biped: MuJoCo stepping and sensor read-out, free of ROS.

One control tick is ``substeps`` physics steps with the torques held. The
sensor read-out is what a physical robot has (IMU, joint encoders and applied
efforts, foot contact switches with their normal force); ground truth (trunk
pose and twist, whole-body CoM, applied push) is read separately and is for
recording and analysis only.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, fields
from typing import Any, NamedTuple

import mujoco
import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.core.episode_end import DivergenceWatch
from mujoco_bridge.core.mjcf import build_model, home_qpos
from mujoco_bridge.core.pushes import PushSchedule
from mujoco_bridge.core.robot import CONTACT_POINTS, FEET, RobotSpec
from mujoco_bridge.core.terrain import Terrain

CONTACT_THRESHOLD_N = 1.0  # a contact switch closes above this normal force


@dataclass(frozen=True)
class SimConfig:
    """Rates of the simulation; validated once here."""

    control_rate_hz: float = 1000.0
    physics_timestep_s: float = 0.0005

    def __post_init__(self) -> None:
        if not (math.isfinite(self.control_rate_hz) and 10.0 <= self.control_rate_hz <= 10000.0):
            raise ValueError(f"control_rate_hz must be in [10, 10000], got {self.control_rate_hz}")
        if not (math.isfinite(self.physics_timestep_s) and 1e-5 <= self.physics_timestep_s <= 0.01):
            raise ValueError(f"physics_timestep_s must be in [1e-5, 0.01], got {self.physics_timestep_s}")
        ratio = 1.0 / (self.control_rate_hz * self.physics_timestep_s)
        if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
            raise ValueError(
                f"the control period must be a whole number of physics steps: "
                f"1/{self.control_rate_hz} Hz over {self.physics_timestep_s} s is {ratio:.4f}"
            )

    @property
    def substeps(self) -> int:
        return round(1.0 / (self.control_rate_hz * self.physics_timestep_s))

    @property
    def control_period_ns(self) -> int:
        return round(1e9 * self.substeps * self.physics_timestep_s)


@dataclass
class SensorReading:
    """What the robot senses at one tick (arrays reused between ticks)."""

    joint_position_rad: NDArray[np.float64]
    joint_velocity_rad_s: NDArray[np.float64]
    joint_effort_nm: NDArray[np.float64]
    imu_orientation_xyzw: NDArray[np.float64]
    imu_angular_velocity_rad_s: NDArray[np.float64]
    imu_linear_acceleration_m_s2: NDArray[np.float64]
    contact_normal_force_n: NDArray[np.float64]  # one per CONTACT_POINTS entry
    # Ankle 6-axis force/torque sensors, (2, 3) in FEET order, in the foot frame (x toe-ward,
    # z up the shank when the sole is flat): the force and torque the shank exerts on the foot
    # (standing: force z = minus the weight above the ankle on that foot).
    ankle_force_n: NDArray[np.float64] = field(default_factory=lambda: np.zeros((2, 3)))
    ankle_torque_nm: NDArray[np.float64] = field(default_factory=lambda: np.zeros((2, 3)))


def _reading_sizes(n_joints: int) -> tuple[int, ...]:
    """Floats of each SensorReading field, in the flat buffer's order (``reading_views``)."""
    return (n_joints, n_joints, n_joints, 4, 3, 3, len(CONTACT_POINTS), 6, 6)


def reading_size(n_joints: int) -> int:
    """Floats in a flat SensorReading (see ``reading_views``)."""
    return sum(_reading_sizes(n_joints))


def reading_views(flat: NDArray[np.float64], n_joints: int) -> SensorReading:
    """A SensorReading whose fields are views into ``flat`` (last axis ``reading_size``): one
    tick's buffer, or a block of ticks (leading axes kept, e.g. (N, size) gives (N, joints) ...)."""
    lead = flat.shape[:-1]
    sizes = _reading_sizes(n_joints)
    ends = np.cumsum(sizes).tolist()
    parts = [flat[..., e - n : e] for e, n in zip(ends, sizes, strict=True)]
    return SensorReading(parts[0], parts[1], parts[2], parts[3], parts[4], parts[5], parts[6],
                         ankle_force_n=parts[7].reshape(*lead, 2, 3), ankle_torque_nm=parts[8].reshape(*lead, 2, 3))


@dataclass
class GroundTruth:
    """Analysis-only state: never fed to a controller."""

    trunk_position_m: NDArray[np.float64]  # world x, y, z of the trunk frame
    trunk_pitch_rad: float
    trunk_linear_velocity_m_s: NDArray[np.float64]  # world frame
    trunk_pitch_rate_rad_s: float
    com_position_m: NDArray[np.float64]
    push_force_n: float
    foot_force_n: dict[str, NDArray[np.float64]]  # world-frame ground reaction force per foot
    foot_torque_nm: dict[str, NDArray[np.float64]]  # about the ankle, world frame
    non_foot_contact: bool
    trunk_quat_wxyz: NDArray[np.float64] = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    trunk_angular_velocity_rad_s: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))  # world
    trunk_roll_rad: float = 0.0  # 3D only (0 on a planar robot)


class FallView(NamedTuple):
    """The ground truth the fall test reads (``episode_end.fall_reason``)."""

    trunk_position_m: list[float]
    non_foot_contact: bool
    trunk_pitch_rad: float
    trunk_roll_rad: float


@dataclass(frozen=True)
class TruthIndex:
    """Where ``BipedSim.ground_truth`` reads in MjData (for a recorder that does it by blocks)."""

    trunk: int  # body
    foot_bodies: tuple[int, ...]  # FEET order
    ankle_joints: tuple[int, ...]  # FEET order
    com_adr: int  # sensordata of the whole-body CoM
    is_3d: bool
    root_pitch_qpos: int = -1  # planar only
    root_dofs: tuple[int, ...] = ()  # planar only: x, z, pitch


def euler_from_quat_wxyz(q: NDArray[np.float64]) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of a unit quaternion, intrinsic z-y-x (yaw, then pitch, then roll)."""
    w, x, y, z = (float(v) for v in q)
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


class BipedSim:
    """A MuJoCo biped built from a robot file and a terrain."""

    def __init__(
        self,
        robot: RobotSpec,
        terrain: Terrain,
        config: SimConfig | None = None,
        pushes: PushSchedule | None = None,
    ) -> None:
        self.robot = robot
        self.terrain = terrain
        self.config = config or SimConfig()
        self.pushes = pushes or PushSchedule()
        self.model = build_model(robot, terrain, timestep_s=self.config.physics_timestep_s)
        self.data = mujoco.MjData(self.model)
        self._torque_limit = robot.torque_limits().astype(np.float64)
        self.joint_names = robot.joint_names
        n_joints = len(self.joint_names)
        self._applied = np.zeros(n_joints)
        self._clock_offset_ns = 0  # keeps the clock monotonic across resets
        self._tick = 0
        self._index_model()
        # One flat buffer under every field (views): a recorder copies a tick's reading in one go.
        self.reading_flat = np.zeros(reading_size(n_joints))
        self._reading = reading_views(self.reading_flat, n_joints)
        # Kept for step(), which runs every tick: properties and views made once.
        self._substeps = self.config.substeps
        self._period_s = self.config.control_period_ns * 1e-9
        self._neg_torque_limit = -self._torque_limit
        self._bind_views()
        self.reset()

    def _bind_views(self) -> None:
        """The views kept into MjData's arrays and into ``reading_flat``: each attribute read of MjData
        makes a new numpy view (its memory stays put), too slow for every tick."""
        d = self.data
        self._watch = DivergenceWatch(d)
        self._ctrl = d.ctrl
        self._sense_sources = (d.qpos, d.qvel, d.sensordata)
        self._truth_sources = (d.cfrc_ext, d.subtree_com, d.xanchor, d.xpos, d.xmat, d.qpos, d.qvel, d.sensordata,
                               d.xfrc_applied)
        self._sensed_tail = self.reading_flat[3 * len(self.joint_names) :]

    def __deepcopy__(self, memo: dict[int, Any]) -> BipedSim:
        """A copy that steps its own MjData. A plain deep copy leaves the kept views as detached
        arrays: the copy's torques never reach its MjData and its sensing freezes (the pre-learning
        search's branches, which copy an Episode, all fell within a second). The copy's reading
        object (shared through ``memo`` with whoever holds it) gets its fields back as views."""
        new = type(self).__new__(type(self))
        memo[id(self)] = new
        for key, value in self.__dict__.items():
            setattr(new, key, copy.deepcopy(value, memo))
        views = reading_views(new.reading_flat, len(new.joint_names))
        for f in fields(SensorReading):
            setattr(new._reading, f.name, getattr(views, f.name))
        new._bind_views()
        return new

    def _index_model(self) -> None:
        m = self.model

        def sid(kind: mujoco.mjtObj, name: str) -> int:
            i = mujoco.mj_name2id(m, kind, name)
            if i < 0:
                raise ValueError(f"generated model lacks {kind.name} {name!r}")
            return int(i)

        def sensor_adr(name: str) -> int:
            return int(m.sensor_adr[sid(mujoco.mjtObj.mjOBJ_SENSOR, name)])

        joints = [sid(mujoco.mjtObj.mjOBJ_JOINT, j) for j in self.joint_names]
        self._qpos_adr = np.array([m.jnt_qposadr[j] for j in joints])
        self._dof_adr = np.array([m.jnt_dofadr[j] for j in joints])
        self._actuator = np.array([sid(mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in self.joint_names])
        if self.robot.is_3d:
            sid(mujoco.mjtObj.mjOBJ_JOINT, "root")
        else:
            self._root_pitch = int(m.jnt_qposadr[sid(mujoco.mjtObj.mjOBJ_JOINT, "root_pitch")])
            self._root_dof = [
                int(m.jnt_dofadr[sid(mujoco.mjtObj.mjOBJ_JOINT, n)]) for n in ("root_x", "root_z", "root_pitch")
            ]
        self._trunk = sid(mujoco.mjtObj.mjOBJ_BODY, "trunk")
        self._quat_adr = sensor_adr("imu_quat")
        self._gyro_adr = sensor_adr("imu_gyro")
        self._accel_adr = sensor_adr("imu_accel")
        self._com_adr = sensor_adr("whole_body_com")
        self._touch_adr = np.array([sensor_adr(f"{p}_touch") for p in CONTACT_POINTS])
        # (2, 3) sensordata indices of each foot's force and torque triples
        self._ft_force_idx = np.array([[sensor_adr(f"{f}_ankle_force") + k for k in range(3)] for f in FEET])
        self._ft_torque_idx = np.array([[sensor_adr(f"{f}_ankle_torque") + k for k in range(3)] for f in FEET])
        q = self._quat_adr
        self._sense_idx = np.concatenate((
            [q + 1, q + 2, q + 3, q], self._gyro_adr + np.arange(3), self._accel_adr + np.arange(3),
            self._touch_adr, self._ft_force_idx.ravel(), self._ft_torque_idx.ravel())).astype(np.intp)
        self._geom_foot = np.full(m.ngeom, -1)  # index into FEET of each contact-point geom
        for p in CONTACT_POINTS:
            self._geom_foot[sid(mujoco.mjtObj.mjOBJ_GEOM, p)] = FEET.index(p.split("_", 1)[0])
        self._ankle_joint = {f: sid(mujoco.mjtObj.mjOBJ_JOINT, f"{f}_ankle") for f in FEET}
        self._foot_body = {f: sid(mujoco.mjtObj.mjOBJ_BODY, f"{f}_foot") for f in FEET}
        self._ankle_joints = np.array([self._ankle_joint[f] for f in FEET])
        self._foot_bodies = np.array([self._foot_body[f] for f in FEET])
        if not any(m.sensor_type[i] == mujoco.mjtSensor.mjSENS_ACCELEROMETER for i in range(m.nsensor)):
            raise ValueError("the model needs its accelerometer: it makes MuJoCo fill cfrc_ext (foot wrenches)")
        self._is_ground = np.array(
            [(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "").startswith("ground") for g in range(m.ngeom)]
        )
        self._is_ground_list: list[bool] = self._is_ground.tolist()
        self._geom_foot_list: list[int] = self._geom_foot.tolist()

    # --- time -----------------------------------------------------------------

    @property
    def tick(self) -> int:
        """Control ticks since construction; never goes back, not even on reset."""
        return self._tick

    @property
    def clock_ns(self) -> int:
        """Simulated time since construction (the /clock value); monotonic across resets."""
        return self._clock_offset_ns + round(self.data.time * 1e9)

    @property
    def episode_time_s(self) -> float:
        return float(self.data.time)

    # --- control --------------------------------------------------------------

    def reset(self, qpos: NDArray[np.float64] | None = None, qvel: NDArray[np.float64] | None = None) -> None:
        """Back to the standing posture (or the given state); the clock keeps counting."""
        if hasattr(self, "data") and self.data.time > 0.0:
            self._clock_offset_ns += round(self.data.time * 1e9)
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:] = home_qpos(self.robot, self.terrain) if qpos is None else qpos
        if qvel is not None:
            self.data.qvel[:] = qvel
        self._applied[:] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def clamp_torques(self, torques_nm: NDArray[np.float64]) -> NDArray[np.float64]:
        """Torque limits from the robot file, enforced here whatever the controller asks."""
        return np.clip(torques_nm, -self._torque_limit, self._torque_limit)

    def step(self, torques_nm: NDArray[np.float64]) -> None:
        """Hold the (clamped) torques for one control period."""
        applied = self._applied
        np.minimum(np.asarray(torques_nm, dtype=np.float64), self._torque_limit, out=applied)
        np.maximum(applied, self._neg_torque_limit, out=applied)  # clamp_torques, in place
        d = self.data
        self._ctrl[self._actuator] = applied
        watch = self._watch
        before = watch.counts()
        model, trunk = self.model, self._trunk
        pushes = self.pushes if self.pushes else None  # pushes can be added while it runs (the bridge)
        if pushes is None:
            mujoco.mj_step(model, d, self._substeps)  # the same steps, one call
        else:
            for _ in range(self._substeps):
                t_clock = (self._clock_offset_ns + d.time * 1e9) * 1e-9
                d.xfrc_applied[trunk, 0] = pushes.force_at(t_clock)
                mujoco.mj_step(model, d)
        self._tick += 1
        if watch.counts() != before:
            # MuJoCo resets the state (and its clock) on a divergence: the time is the tick count's.
            watch.check(before, self._tick * self._period_s)

    # --- read-out -------------------------------------------------------------

    def sense(self) -> SensorReading:
        """Real sensing only: IMU, joint encoders, applied efforts, contact switches."""
        r, (qpos, qvel, sensordata) = self._reading, self._sense_sources
        # Gathers straight into the reading's buffer (reading_views' order): the IMU (quaternion
        # as x, y, z, w), the contact switches and the ankle F/T in one.
        qpos.take(self._qpos_adr, out=r.joint_position_rad)
        qvel.take(self._dof_adr, out=r.joint_velocity_rad_s)
        r.joint_effort_nm[:] = self._applied
        sensordata.take(self._sense_idx, out=self._sensed_tail)
        return r

    @property
    def truth_index(self) -> TruthIndex:
        return TruthIndex(self._trunk, tuple(self._foot_bodies.tolist()), tuple(self._ankle_joints.tolist()),
                          self._com_adr, self.robot.is_3d,
                          -1 if self.robot.is_3d else self._root_pitch,
                          () if self.robot.is_3d else tuple(self._root_dof))

    def non_foot_contact(self) -> bool:
        """A robot geom touching the ground that is not one of the eight contact points: a fall."""
        d = self.data
        n = d.ncon
        if n:
            is_ground, geom_foot = self._is_ground_list, self._geom_foot_list
            for g0, g1 in d.contact.geom[:n].tolist():
                if geom_foot[g1 if is_ground[g0] else g0] < 0:
                    return True
        return False

    def fall_view(self) -> FallView:
        """What the fall test reads of ground truth, without the rest (it runs every few ticks)."""
        d = self.data
        if self.robot.is_3d:
            roll, pitch, _ = euler_from_quat_wxyz(d.qpos[3:7])
        else:
            pitch, roll = float(d.qpos[self._root_pitch]), 0.0
        return FallView(d.xpos[self._trunk].tolist(), self.non_foot_contact(), float(pitch), float(roll))

    def ground_truth(self) -> GroundTruth:
        # MjData's arrays as views kept at construction: each attribute read makes a new one.
        cfrc_ext, subtree_com, xanchor, xpos, xmat, qpos, qvel, sensordata, xfrc_applied = self._truth_sources
        non_foot = self.non_foot_contact()
        # cfrc_ext: the contact wrench on each body, MuJoCo's sum of the same contact forces as
        # mj_contactForce gives one by one, about the subtree CoM of the tree (the trunk).
        # Filled by mj_rnePostConstraint, which the accelerometer's presence makes every step run.
        # Plain floats: numpy's per-call cost dominates arrays this small (a tick's budget).
        wrenches = cfrc_ext[self._foot_bodies].tolist()  # FEET order: torque, then force
        cx, cy, cz = subtree_com[self._trunk].tolist()
        forces, torques = {}, {}
        for foot, (tx, ty, tz, fx, fy, fz), (ax, ay, az) in zip(FEET, wrenches,
                                                                xanchor[self._ankle_joints].tolist(), strict=True):
            lx, ly, lz = cx - ax, cy - ay, cz - az
            forces[foot] = np.array((fx, fy, fz))
            # moved from the CoM to the ankle: + lever x force
            torques[foot] = np.array((tx + ly * fz - lz * fy, ty + lz * fx - lx * fz, tz + lx * fy - ly * fx))
        if self.robot.is_3d:
            quat = qpos[3:7].copy()
            roll, pitch, _ = euler_from_quat_wxyz(quat)
            omega = xmat[self._trunk].reshape(3, 3) @ qvel[3:6]  # body-frame rates to world
            linear = qvel[0:3].copy()
        else:
            pitch, roll = float(qpos[self._root_pitch]), 0.0
            half = 0.5 * pitch
            quat = np.array([math.cos(half), 0.0, math.sin(half), 0.0])
            dof = self._root_dof
            omega = np.array([0.0, qvel[dof[2]], 0.0])
            linear = np.array([qvel[dof[0]], 0.0, qvel[dof[1]]])
        return GroundTruth(
            trunk_position_m=xpos[self._trunk].copy(),
            trunk_pitch_rad=float(pitch),
            trunk_linear_velocity_m_s=linear,
            trunk_pitch_rate_rad_s=float(omega[1]),
            com_position_m=sensordata[self._com_adr : self._com_adr + 3].copy(),
            push_force_n=float(xfrc_applied[self._trunk, 0]),
            foot_force_n=forces,
            foot_torque_nm=torques,
            non_foot_contact=non_foot,
            trunk_quat_wxyz=quat,
            trunk_angular_velocity_rad_s=omega,
            trunk_roll_rad=float(roll),
        )

    def warnings(self) -> dict[str, int]:
        """MuJoCo warnings raised so far, by kind (empty when healthy)."""
        out = {}
        for i in range(int(mujoco.mjtWarning.mjNWARNING)):
            n = int(self.data.warning[i].number)
            if n:
                out[mujoco.mjtWarning(i).name] = n
        return out

"""In-process walking episodes: BipedSim + WalkingController (+ InprocRecorder), deterministic.

An episode starts at a right touch-down (t = t2) in the pattern's posture:
trunk upright, moving forward at ``v0``, the right (stance) foot flat and at
rest, the left foot on the ground at the instant it leaves it. The joint rates
are computed from the legs' kinematics so that nothing slips at t = 0 (a
trunk speed given with the joints at rest would drag the stance foot):

- stance leg rigid (knee rate 0), rotating about the ankle so the hip moves
  at ``v0`` forward; the hip's vertical rate follows from that rotation;
- swing leg rigid too, rotating about the hip so its foot has no horizontal
  velocity (it then only lifts);
- ankle rates keep both soles' world angle constant.

Parameter changes (scenario files, ``tfs walk SCENARIO.yaml``): at its time
a change to ``/tfs_pattern_gen`` is applied to the controller's pattern at once
(phase kept, as the node republishes /tfs_pattern); one to ``/tfs_supervisor``
sets a supervisor parameter. With a supervisor, its decisions at touch-down
and X = 0 (core.supervisor) are applied the same way, plus the stance phase
shift and the swing sole's slope, all at the deciding tick; the graph does the
same through /tfs_pattern_gen's parameter services and /tfs_controller/phase_shift_s,
a few ms of sim time later (supervisor_node, controller_node).

The recording follows the bridge's tick order: the state and ground-truth
messages of a tick at ``sim.clock_ns``, then the controller's JointState
command stamped with that tick, then ``sim.step``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.core.episode_end import (
    FALL_CHECK_TICKS,
    SimulationDivergedError,
    fall_reason,
)
from mujoco_bridge.core.mjcf import standing_hip_height
from mujoco_bridge.core.pushes import Push, PushSchedule
from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.core.scenario import ParameterChange
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N, BipedSim, SensorReading, SimConfig
from mujoco_bridge.core.terrain import Terrain
from tfs_controller.core.gains import WalkingGains, gains_for_robot
from tfs_controller.core.lateral_damping import CoMModel
from tfs_controller.core.slope_adaptation import load_slope_model
from tfs_controller.core.standing import StandingController, StandingGains
from tfs_controller.core.step_length import LegGeometry
from tfs_controller.core.supervisor import GaitEventDetector, Supervisor, apply_params
from tfs_controller.core.support import RIGHT
from tfs_controller.core.walking import WalkingController, leg_slice, touchdown_phase
from tfs_controller.core.walking3d import WalkingController3D, frontal_gains_for_robot
from tfs_controller.initial_state_3d import LateralStart, initial_state_3d, natural_roll_rate_rad_s
from tfs_pattern_gen.core.frontal import FrontalPattern
from tfs_pattern_gen.core.tfs import TfsPattern

TRACE_TICKS = 10


@dataclass
class EpisodeResult:
    fell: bool
    fall_time_s: float | None
    fall_reason: str | None
    sim_time_s: float
    touchdowns: int
    touchdown_times_s: list[float] = field(default_factory=list)
    touchdown_speeds_mps: list[float] = field(default_factory=list)
    distance_m: float = 0.0
    bag: str | None = None
    trace_t_s: list[float] = field(default_factory=list)  # every TRACE_TICKS ticks, for plots
    trace_vx_mps: list[float] = field(default_factory=list)  # trunk forward speed
    warnings: dict[str, int] = field(default_factory=dict)
    diverged: str | None = None  # why the physics blew up (SimulationDivergedError), ending the run
    touchdown_step_lengths_m: list[float] = field(default_factory=list)  # ground truth, ankle to ankle
    touchdown_slopes_rad: list[float] = field(default_factory=list)  # sensed by the supervisor (eq 5.18)
    applied_changes: list[tuple[float, str, str, float]] = field(default_factory=list)  # (t, source, name, value)


PATTERN_NODE, SUPERVISOR_NODE = "/tfs_pattern_gen", "/tfs_supervisor"


def make_supervisor(robot: RobotSpec, pattern: TfsPattern, slope_rad: float = 0.0,
                    pattern_name: str = "x_sym") -> Supervisor:
    """The supervisor an episode (and the ROS node) uses: geometry from the robot file."""
    geo = LegGeometry(robot.thigh.length_m, robot.shank.length_m)
    return Supervisor(pattern, geo, load_slope_model(pattern=pattern_name), slope_rad)


def _leg_geometry(robot: RobotSpec) -> tuple[float, float]:
    return robot.thigh.length_m, robot.shank.length_m


def initial_state(
    robot: RobotSpec, terrain: Terrain, pattern: TfsPattern, v0: float, slope_rad: float = 0.0
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(qpos, qvel) at the right touch-down in the pattern's posture, no slip (module docstring)."""
    l1, l2 = _leg_geometry(robot)
    traj = pattern.at_phase(touchdown_phase(pattern, RIGHT), slope_rad)
    q = traj.q[:, 0].copy()

    def rel(leg: int) -> tuple[float, float]:  # ankle relative to the hip, trunk upright
        h, k = q[leg_slice(leg)][:2]
        return -(l1 * math.sin(h) + l2 * math.sin(h + k)), -(l1 * math.cos(h) + l2 * math.cos(h + k))

    (xr, zr), (xl, zl) = rel(RIGHT), rel(1 - RIGHT)
    s = terrain.slope_at(0.0)
    fh = robot.foot.height_m
    # Right ankle above the ground point x = 0; the lower foot touches the ground.
    root_x = -fh * math.sin(s) - xr
    ground = terrain.height_at(0.0) + fh * math.cos(s)
    root_z = ground - zr
    if zl < zr:  # left sole lower (terrain or pattern): lift so it does not start inside the ground
        root_z = terrain.height_at(root_x + xl) + fh * math.cos(s) - zl
    qpos = np.concatenate([[root_x, root_z, 0.0], q])

    qvel = np.zeros(9)
    # Stance (right): rigid leg about the ankle; hip moves at v0 forward.
    sl = leg_slice(RIGHT)
    h, k = q[sl][:2]
    hd = v0 / (l1 * math.cos(h) + l2 * math.cos(h + k))
    vz = -(l1 * math.sin(h) + l2 * math.sin(h + k)) * hd
    qvel[0], qvel[1] = v0, vz
    qvel[3 + sl.start : 3 + sl.stop] = (hd, 0.0, -hd)
    # Swing (left): rigid leg about the hip; its foot keeps no horizontal velocity.
    sw = leg_slice(1 - RIGHT)
    h, k = q[sw][:2]
    hd_sw = v0 / (l1 * math.cos(h) + l2 * math.cos(h + k))
    qvel[3 + sw.start : 3 + sw.stop] = (hd_sw, 0.0, -hd_sw)
    return qpos, qvel


def start_state(robot: RobotSpec, terrain: Terrain, pattern: TfsPattern, v0: float, slope_rad: float = 0.0,
                lateral: LateralStart | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(qpos, qvel) an episode (and a graph run) starts from: ``initial_state``, and on a 3D
    robot the lateral state too (initial_state_3d; ``lateral`` None: hip roll 0 at the robot's
    natural roll rate for the pattern's step period, ``natural_roll_rate_rad_s``)."""
    qpos, qvel = initial_state(robot, terrain, pattern, v0, slope_rad)
    if robot.is_3d:
        ankle_z = terrain.height_at(0.0) + robot.foot.height_m * math.cos(terrain.slope_at(0.0))
        if lateral is None:
            lateral = LateralStart(0.0, natural_roll_rate_rad_s(robot, 0.5 * pattern.cycle_period_s))
        qpos, qvel = initial_state_3d(robot, qpos, qvel, ankle_z, lateral)
    return qpos, qvel


ANKLE_BUDGET_FRACTION = 1.0  # of the static toe moment, on level ground
ANKLE_BUDGET_SLOPE_PER_RAD = 2.3  # fraction lost per radian of slope (-10 deg: 0.6; 0.7 still runs away)
ANKLE_BUDGET_MIN_FRACTION = 0.5


def ankle_budget(robot: RobotSpec, slope_rad: float = 0.0,
                 fraction: float | None = None) -> tuple[float, float] | None:
    """Stance-ankle torque range ``(lo, hi)``: toe side at most ``fraction m g cos(slope) l_toe``.

    A larger toe-down torque than the whole weight on the toe can react only lifts the heel:
    the foot rocks onto its toe and the stance leg loses its pivot (on the -10 deg slope the
    robot then tips forward and runs away). On a slope the margin is larger (``fraction``
    falls with |slope|: the sole must also brake the weight's component along the slope,
    and the toe-side reserve is what keeps the foot flat). The heel side is left unbounded
    (-inf): bounding it too (``-m g cos(slope) l_heel``) shrank the flat x_sym basin to 0.6-1.0 m/s.
    """
    if fraction is None:
        fraction = max(ANKLE_BUDGET_FRACTION - ANKLE_BUDGET_SLOPE_PER_RAD * abs(slope_rad),
                       ANKLE_BUDGET_MIN_FRACTION)
    if fraction <= 0:
        return None
    w = robot.total_mass_kg() * 9.81 * math.cos(slope_rad) * fraction
    return -math.inf, w * robot.foot.toe_length_m


def make_controller(
    robot: RobotSpec,
    pattern: TfsPattern,
    gains: WalkingGains | None = None,
    slope_rad: float = 0.0,
    frontal: FrontalPattern | None = None,
    heading_gain: float = 0.0,
) -> WalkingController:
    """The controller an episode (and the ROS node) uses for ``robot`` (3D: ``frontal`` required;
    its ``damping``, when set, selects strategy 2's stance ankle, eqs 7.1-7.3, with the robot's
    mass model for the sensed CoM velocity; ``heading_gain``: the swing hip yaw's heading hold,
    0 = eq 6.7, ``WalkingController3D``)."""
    leg = robot.thigh.length_m + robot.shank.length_m
    standing = StandingController(StandingGains.for_robot(robot.total_mass_kg(), leg))
    common: dict[str, Any] = dict(
        stance=RIGHT,
        slope_rad=slope_rad,
        torque_limits_nm=robot.torque_limits(),
        standing=standing,
        ankle_budget_nm=ankle_budget(robot, slope_rad),
        ankle_budget_for=lambda slope: ankle_budget(robot, slope),
    )
    if heading_gain and not robot.is_3d:
        raise ValueError(f"robot {robot.name} is planar: heading_gain needs a 3D robot (hip yaw joints)")
    if robot.is_3d:
        if frontal is None:
            raise ValueError(f"robot {robot.name} is 3D: its controller needs a frontal (hip-roll) pattern")
        roll_budget = robot.total_mass_kg() * 9.81 * 0.5 * robot.foot.width_m
        return WalkingController3D(pattern, gains or gains_for_robot(robot), frontal=frontal,
                                   frontal_gains=frontal_gains_for_robot(robot), ankle_roll_budget_nm=roll_budget,
                                   com_model=CoMModel.for_robot(robot), heading_gain=heading_gain, **common)
    return WalkingController(pattern, gains or gains_for_robot(robot), **common)


def run_episode(
    robot: RobotSpec,
    terrain: Terrain,
    pattern: TfsPattern,
    v0: float,
    duration_s: float,
    pushes: list[Push] | tuple[Push, ...] = (),
    seed: int = 0,
    bag_dir: Path | str | None = None,
    *,
    gains: WalkingGains | None = None,
    slope_rad: float = 0.0,
    stop_on_fall: bool = True,
    parameter_changes: list[ParameterChange] | tuple[ParameterChange, ...] = (),
    supervisor: Supervisor | None = None,
    tick_hook: Callable[[BipedSim, SensorReading, WalkingController], None] | None = None,
    frontal: FrontalPattern | None = None,
    lateral: LateralStart | None = None,
    heading_gain: float = 0.0,
) -> EpisodeResult:
    """One walking episode. ``bag_dir`` None: nothing recorded (for searches).

    ``tick_hook(sim, sensed, controller)`` runs every control tick after the controller (for
    learners and estimators: they read ``sensed`` and the controller; ``sim`` only to compare
    against its ground truth, never to decide).

    The simulation and controller have no randomness; ``seed`` is kept for the
    interface (and recorded) so that a noisy variant stays reproducible.
    """
    episode = Episode(robot, terrain, pattern, v0, duration_s, pushes, seed, bag_dir, gains=gains,
                      slope_rad=slope_rad, stop_on_fall=stop_on_fall, parameter_changes=parameter_changes,
                      supervisor=supervisor, tick_hook=tick_hook, frontal=frontal, lateral=lateral,
                      heading_gain=heading_gain)
    try:
        while episode.tick():
            pass
    finally:
        episode.close()
    return episode.result


class Episode:
    """``run_episode`` one control tick at a time (``tick``), for callers that must act between
    ticks (a Gymnasium environment steps it to the next gait decision). ``close`` ends it."""

    def __init__(
        self,
        robot: RobotSpec,
        terrain: Terrain,
        pattern: TfsPattern,
        v0: float,
        duration_s: float,
        pushes: list[Push] | tuple[Push, ...] = (),
        seed: int = 0,
        bag_dir: Path | str | None = None,
        *,
        gains: WalkingGains | None = None,
        slope_rad: float = 0.0,
        stop_on_fall: bool = True,
        parameter_changes: list[ParameterChange] | tuple[ParameterChange, ...] = (),
        supervisor: Supervisor | None = None,
        tick_hook: Callable[[BipedSim, SensorReading, WalkingController], None] | None = None,
        frontal: FrontalPattern | None = None,
        lateral: LateralStart | None = None,
        heading_gain: float = 0.0,
        record_block_ticks: int | None = None,
    ) -> None:
        """``record_block_ticks``: ticks recorded at once (``BlockRecorder``; None: its default);
        0 records each tick as it happens (the older path, kept to check the block one against)."""
        np.random.default_rng(seed)  # no stochastic element yet: a fixed seed documents that
        self.sim = sim = BipedSim(robot, terrain, SimConfig(control_rate_hz=1000.0, physics_timestep_s=0.0005),
                                  PushSchedule(pushes))
        sim.reset(*start_state(robot, terrain, pattern, v0, slope_rad, lateral))
        self.ctrl = make_controller(robot, pattern, gains, slope_rad, frontal, heading_gain)
        self.dt = 1.0 / sim.config.control_rate_hz
        self.n_ticks = round(duration_s / self.dt)
        self.stand_z = standing_hip_height(robot)
        self.stop_on_fall = stop_on_fall
        self.supervisor = supervisor
        self.tick_hook = tick_hook
        self.recorder: Any = None
        self.block: Any = None  # a BlockRecorder: the recorder's per-tick topics by blocks
        if bag_dir is not None:
            from mujoco_bridge.inproc_recorder import InprocRecorder  # rclpy only when recording
            from mujoco_bridge.state_cdr import JointStateCdr, StateCdr
            from mujoco_bridge.state_msgs import JOINT_COMMANDS, REFERENCE

            self._cmd_topics = (JOINT_COMMANDS, REFERENCE)
            self.recorder = InprocRecorder(Path(bag_dir), robot=robot)  # + /robot_description, /tf
            if record_block_ticks != 0:
                from mujoco_bridge.block_recorder import BLOCK_TICKS, BlockRecorder

                self.block = BlockRecorder(self.recorder, sim, record_block_ticks or BLOCK_TICKS)
            else:
                # The bridge's messages, written straight from the simulation's arrays (state_cdr).
                self.state_cdr = StateCdr(sim)
                self.cmd_cdr = JointStateCdr(robot.joint_names, ("effort",))
                self.ref_cdr = JointStateCdr(robot.joint_names, ("position", "velocity"))
        self.result = EpisodeResult(False, None, None, 0.0, 0, bag=None if bag_dir is None else str(bag_dir))
        self.x_start = float(sim.data.qpos[0])
        self.schedule = sorted(parameter_changes, key=lambda c: c.t_s)
        geo = LegGeometry(robot.thigh.length_m, robot.shank.length_m)
        self.detector = GaitEventDetector(geo, robot.trunk.com_offset_m)
        self.ankles = [sim.model.joint(f"{f}_ankle").id for f in ("left", "right")]
        self.ticks_done = 0
        self.closed = False

    def apply(self, changes: dict[str, float], source: str) -> None:
        """Pattern parameter changes, as ``/tfs_pattern_gen`` applies them."""
        if changes:
            self.ctrl.set_pattern(apply_params(self.ctrl.pattern, changes))
            self.result.applied_changes.extend((self.sim.episode_time_s, source, k, float(v))
                                               for k, v in changes.items())

    @property
    def done(self) -> bool:
        return (self.ticks_done >= self.n_ticks or (self.result.fell and self.stop_on_fall)
                or self.result.diverged is not None)

    def tick(self) -> bool:
        """One control tick; False once the episode is over (its duration, or a fall)."""
        if self.done:
            return False
        sim, ctrl, result, supervisor = self.sim, self.ctrl, self.result, self.supervisor
        dt = self.dt
        stamp = sim.clock_ns
        s = sim.sense()
        truth = None
        block = self.block
        if block is not None:
            block.capture_state(stamp)
        elif self.recorder is not None:
            truth = sim.ground_truth()
            rec = self.recorder
            rec.record_raw(stamp, self.state_cdr.state(stamp, s))
            rec.record_tf_joints(stamp, sim.joint_names, s.joint_position_rad)
            rec.record_raw(stamp, self.state_cdr.ground_truth(stamp, truth))
            w, x, y, z = truth.trunk_quat_wxyz
            rec.record_tf_base(stamp, truth.trunk_position_m, (x, y, z, w))
        while self.schedule and self.schedule[0].t_s <= sim.episode_time_s + 1e-9:
            change = self.schedule.pop(0)
            if change.node == PATTERN_NODE:
                self.apply({change.name: float(change.value)}, "scenario")
                if supervisor is not None:
                    supervisor.observe({change.name: float(change.value)})
            elif supervisor is not None:
                supervisor.set(change.name, change.value)
        before = ctrl.support.touchdowns
        tau = ctrl.torques(
            s.joint_position_rad,
            s.joint_velocity_rad_s,
            s.imu_orientation_xyzw,
            s.imu_angular_velocity_rad_s,
            s.contact_normal_force_n > CONTACT_THRESHOLD_N,
            dt,
        )
        if self.tick_hook is not None:
            self.tick_hook(sim, s, ctrl)
        if ctrl.support.touchdowns != before:
            result.touchdown_times_s.append(sim.episode_time_s)
            result.touchdown_speeds_mps.append(float(sim.data.qvel[0]))
            ax = [float(sim.data.xanchor[j][0]) for j in self.ankles]
            result.touchdown_step_lengths_m.append(ax[ctrl.stance] - ax[1 - ctrl.stance])
        if supervisor is not None:
            pitch = ctrl.pitch_rad
            # The /clock stamp's seconds, as the graph's controller times its events (MuJoCo's
            # accumulated data.time differs from it by ~1e-13 s, which the gait amplifies).
            event = self.detector.update(stamp * 1e-9, ctrl.stance, s.joint_position_rad, pitch,
                                         ctrl.landing_sole_rad)
            if event is not None:
                slope_before = supervisor.slope_rad
                handler = supervisor.on_touchdown if event.kind == "touchdown" else supervisor.on_midstance
                self.apply(handler(event), f"supervisor@{event.kind}")
                if supervisor.slope_rad != slope_before:
                    ctrl.set_pattern(ctrl.pattern, supervisor.slope_rad)
                if supervisor.phase_shift_s is not None:
                    ctrl.shift_stance_phase(supervisor.phase_shift_s)
                if event.kind == "touchdown":
                    result.touchdown_slopes_rad.append(supervisor.state.slopes_rad[-1])
        if block is not None:
            if ctrl.mode == "walk":
                block.capture_command(tau, ctrl.q_ref, ctrl.qd_ref)
            else:
                block.capture_command(tau)
        elif self.recorder is not None:
            payloads = [(self._cmd_topics[0], self.cmd_cdr.encode(stamp, tau))]
            if ctrl.mode == "walk":
                payloads.append((self._cmd_topics[1], self.ref_cdr.encode(stamp, ctrl.q_ref, ctrl.qd_ref)))
            self.recorder.record_raw(stamp, payloads)
        tick = self.ticks_done
        if tick % TRACE_TICKS == 0:
            result.trace_t_s.append(sim.episode_time_s)
            result.trace_vx_mps.append(float(sim.data.qvel[0]))
        if tick % FALL_CHECK_TICKS == 0:
            reason = fall_reason(sim, self.stand_z, truth)  # the state has not moved since it was read
            if reason is not None and not result.fell:
                result.fell, result.fall_time_s, result.fall_reason = True, sim.episode_time_s, reason
                if self.stop_on_fall:
                    return False
        try:
            sim.step(tau)
        except SimulationDivergedError as err:
            result.diverged = str(err)
            return False
        self.ticks_done += 1
        return not self.done

    def _finish_counts(self) -> None:
        result, sim = self.result, self.sim
        result.sim_time_s = sim.episode_time_s
        result.touchdowns = self.ctrl.support.touchdowns
        result.distance_m = float(sim.data.qpos[0]) - self.x_start

    def close(self) -> EpisodeResult:
        """Close the bag (if any) and return the result; safe to call twice."""
        if not self.closed:
            self.closed = True
            if self.block is not None:
                self.block.close()
            elif self.recorder is not None:
                self.recorder.close()
            self._finish_counts()
            self.result.warnings = self.sim.warnings()
        return self.result


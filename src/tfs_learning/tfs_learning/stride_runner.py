"""The stride agent inside an in-process walking episode (the engine of ``tfs walk``).

``StrideAgentHook`` is the episode's per-tick hook: every tick it feeds the push-force observer
and the step's constraint record from sensed values only (encoders, IMU, ankle force/torque
sensors, contact switches, the torques the controller commanded); at each touch-down it closes
the agent's last decision and sets the next omega_h on the controller's pattern (what the node
does through ``/tfs_pattern_gen``'s parameter service). Ground truth is read only into the log.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mujoco_bridge.core.pushes import Push
from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N, BipedSim, SensorReading
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.slope_adaptation import load_slope_model
from tfs_controller.core.step_length import LegGeometry, ankle_from_hip
from tfs_controller.core.supervisor import GaitEventDetector, apply_params
from tfs_controller.core.support import FOOT_SWITCHES
from tfs_controller.core.walking import WalkingController
from tfs_controller.episode import EpisodeResult, run_episode
from tfs_learning.core.push_force import PushForceObserver
from tfs_learning.core.push_posture import PushPosture, PushPostureConfig
from tfs_learning.core.stride_agent import StepRecord, StrideAgent
from tfs_pattern_gen.core.tfs import TfsPattern

FORCE_CLASSES_N = ((10.0, 20.0), (30.0, 40.0), (50.0, 60.0))  # 5.1.1: [10, 30) -> 20, ... ([50, inf) -> 60)


def force_class(force_n: float) -> float:
    """f_t as the agent sees it (5.1.1: "f in [10, 30) => f_t = 20"): 0, +-20, +-40 or +-60 N."""
    out = 0.0
    for lower, value in FORCE_CLASSES_N:
        if abs(force_n) >= lower:
            out = value
    return math.copysign(out, force_n) if out else 0.0


@dataclass
class AgentLog:
    t_s: list[float] = field(default_factory=list)  # decision times (touch-downs)
    omega_rad_s: list[float] = field(default_factory=list)
    source: list[str] = field(default_factory=list)
    force_class_n: list[float] = field(default_factory=list)
    tick_t_s: list[float] = field(default_factory=list)  # every DECIMATION ticks
    force_estimate_n: list[float] = field(default_factory=list)
    force_true_n: list[float] = field(default_factory=list)  # ground truth, for the report only

    def force_rms_error_n(self) -> float:
        e = np.asarray(self.force_estimate_n) - np.asarray(self.force_true_n)
        return float(np.sqrt(np.mean(e ** 2))) if e.size else math.nan


DECIMATION = 10


class StrideAgentHook:
    """Per-tick hook of ``run_episode`` driving a ``StrideAgent`` (module docstring)."""

    def __init__(self, agent: StrideAgent | None, robot: RobotSpec, dt_s: float = 0.001,
                 posture: PushPosture | None = None) -> None:
        """``posture``: also walk each sensed push as its equivalent slope (``push_posture``)."""
        self.agent = agent
        self.dt = dt_s
        self.posture = posture
        self.observer = PushForceObserver(robot)
        self.geo = LegGeometry(robot.thigh.length_m, robot.shank.length_m)
        self.detector = GaitEventDetector(self.geo, robot.trunk.com_offset_m)
        self.record = StepRecord()
        self.log = AgentLog()
        self._touchdowns = 0
        self._tick = 0
        self.last_state: np.ndarray | None = None

    def state(self, s: SensorReading, ctrl: WalkingController) -> np.ndarray:
        q, pitch, st = s.joint_position_rad, ctrl.pitch_rad, ctrl.stance
        x = self.detector.com_x(q, st, pitch)
        _, z = ankle_from_hip(q[3 * st], q[3 * st + 1], self.geo, pitch)
        theta_p = math.atan2(x, -float(z))
        v_p = self.observer.momentum(q, s.joint_velocity_rad_s, pitch, float(s.imu_angular_velocity_rad_s[1]),
                                     st) / self.observer.body.mass_kg
        return np.array([theta_p, v_p, force_class(self.observer.force_n)])

    def __call__(self, sim: BipedSim, s: SensorReading, ctrl: WalkingController) -> None:
        q, st = s.joint_position_rad, ctrl.stance
        closed = s.contact_normal_force_n > CONTACT_THRESHOLD_N
        loaded = [bool(closed[list(FOOT_SWITCHES[leg])].any()) for leg in (0, 1)]
        f = self.observer.update(q, s.joint_velocity_rad_s, ctrl.pitch_rad, float(s.imu_angular_velocity_rad_s[1]),
                                 s.ankle_force_n, loaded, st, self.dt)
        if self.posture is not None:
            offsets = self.posture.update(f, sim.episode_time_s)
            if offsets is not None:
                ctrl.set_pattern(ctrl.pattern.with_changes(c_h=offsets[0], c_k=offsets[1]))
        e = self.detector.com_x(q, st, ctrl.pitch_rad) - self.detector.com_x(ctrl.q_ref, st, 0.0)
        self.record.add(e, float(np.abs(s.joint_effort_nm).sum()), self.observer.body.foot_pitch(q, ctrl.pitch_rad, st))
        if self._tick % DECIMATION == 0:
            self.log.tick_t_s.append(sim.episode_time_s)
            self.log.force_estimate_n.append(f)
            self.log.force_true_n.append(sim.ground_truth().push_force_n)
        self._tick += 1
        if ctrl.support.touchdowns == self._touchdowns:
            return
        self._touchdowns = ctrl.support.touchdowns
        now = sim.episode_time_s
        state = self.state(s, ctrl)
        self.last_state = state
        if self.agent is None:
            return
        ok = not self.agent.step_failed(self.record) if self.record.ticks else True
        self.agent.learn(self.record, state, fell=False)
        omega_now = ctrl.pattern.omega_h_rad_s
        omega = self.agent.decide(state, omega_now, ok)
        if abs(omega - omega_now) > 1e-12:
            ctrl.set_pattern(apply_params(ctrl.pattern, {"omega_h_rad_s": omega}))
        self.log.t_s.append(now)
        self.log.omega_rad_s.append(omega)
        self.log.source.append(self.agent.last_source)
        self.log.force_class_n.append(float(state[2]))
        self.record = StepRecord()

    def finish(self, fell: bool) -> None:
        """The episode ended: a fall closes the last decision as a failure."""
        if self.agent is not None and fell:
            self.agent.learn(self.record, None, fell=True)


def push_posture_for(robot: RobotSpec, pattern_name: str, config: PushPostureConfig | None = None) -> PushPosture:
    """The push posture of a basic pattern (its slope regressions; ``config`` None: the shipped
    config/push_posture.yaml); ValueError when it has none."""
    model = load_slope_model(pattern=pattern_name)
    if model is None or model.up is None:
        raise ValueError(f"pattern {pattern_name!r} has no up-slope regression in config/slope_regression.yaml "
                         "(tfs sweep slope fits one): no push posture")
    return PushPosture(model, robot.total_mass_kg(), config)


def run_with_agent(robot: RobotSpec, pattern: TfsPattern, agent: StrideAgent | None, v0: float,
                   duration_s: float, pushes: list[Push], posture: PushPosture | None = None,
                   **episode: Any) -> tuple[EpisodeResult, AgentLog]:
    """One in-process episode on flat ground with the agent (None: the baseline, still logged)."""
    hook = StrideAgentHook(agent, robot, posture=posture)
    res = run_episode(robot, parse_terrain("flat"), pattern, v0, duration_s, pushes, tick_hook=hook, **episode)
    hook.finish(res.fell)
    return res, hook.log

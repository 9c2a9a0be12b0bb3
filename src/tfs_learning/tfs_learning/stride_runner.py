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
from pathlib import Path
from typing import Any

import numpy as np

from mujoco_bridge.core.pushes import Push
from mujoco_bridge.core.robot import RobotSpec
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N, BipedSim, SensorReading
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.push_posture import PushPosture
from tfs_controller.core.push_stiffness import PushStiffness
from tfs_controller.core.stride_sensing import StepSummary, StrideSensing, StrideState
from tfs_controller.core.supervisor import apply_params
from tfs_controller.core.support import FOOT_SWITCHES
from tfs_controller.core.walking import WalkingController
from tfs_controller.episode import EpisodeResult, run_episode
from tfs_learning.core.stride_agent import StrideAgent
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

    def add_decision(self, t_s: float, omega_rad_s: float, source: str, force_class_n: float) -> None:
        self.t_s.append(t_s)
        self.omega_rad_s.append(omega_rad_s)
        self.source.append(source)
        self.force_class_n.append(force_class_n)

    def force_rms_error_n(self) -> float:
        e = np.asarray(self.force_estimate_n) - np.asarray(self.force_true_n)
        return float(np.sqrt(np.mean(e ** 2))) if e.size else math.nan


DECIMATION = 10


class StrideAgentHook:
    """Per-tick hook of ``run_episode`` driving a ``StrideAgent`` (module docstring)."""

    def __init__(self, agent: StrideAgent | None, robot: RobotSpec, dt_s: float = 0.001,
                 posture: PushPosture | None = None, stiffness: PushStiffness | None = None) -> None:
        """``posture``: also walk each sensed push as its equivalent slope (``push_posture``);
        ``stiffness``: and with a stiffer stance knee (``tfs_controller.core.push_stiffness``)."""
        self.agent = agent
        self.dt = dt_s
        self.posture = posture
        self.stiffness = stiffness
        self._gains: Any = None  # the controller's own gains while the stiffness reflex is on
        self.sensing = StrideSensing(robot)
        self.log = AgentLog()
        self._touchdowns = 0
        self._tick = 0
        self.last_state: StrideState | None = None  # at the last touch-down
        self.push_force_n = 0.0  # the push-force observer's estimate at the last tick
        self.policy = ""  # the policy file the agent came from, for reports

    def __call__(self, sim: BipedSim, s: SensorReading, ctrl: WalkingController) -> None:
        q, st = s.joint_position_rad, ctrl.stance
        closed = s.contact_normal_force_n > CONTACT_THRESHOLD_N
        loaded = [bool(closed[list(FOOT_SWITCHES[leg])].any()) for leg in (0, 1)]
        pitch_rate = float(s.imu_angular_velocity_rad_s[1])
        f = self.sensing.update(q, s.joint_velocity_rad_s, ctrl.pitch_rad, pitch_rate, s.ankle_force_n, loaded, st,
                                ctrl.q_ref, float(np.abs(s.joint_effort_nm).sum()), self.dt)
        self.push_force_n = f
        if self.stiffness is not None and self.stiffness.update(f, self.dt):
            if self.stiffness.active:
                self._gains = ctrl.gains  # the gains the reflex gives back when it lets go
            ctrl.set_gains(self.stiffness.applied(self._gains))
        if self.posture is not None:
            offsets = self.posture.update(f, sim.episode_time_s)
            if offsets is not None:
                ctrl.set_pattern(ctrl.pattern.with_changes(c_h=offsets[0], c_k=offsets[1]))
        if self._tick % DECIMATION == 0:
            self.log.tick_t_s.append(sim.episode_time_s)
            self.log.force_estimate_n.append(f)
            self.log.force_true_n.append(sim.ground_truth().push_force_n)
        self._tick += 1
        if ctrl.support.touchdowns == self._touchdowns:
            return
        self._touchdowns = ctrl.support.touchdowns
        state = self.last_state = self.sensing.touchdown(q, s.joint_velocity_rad_s, ctrl.pitch_rad, pitch_rate, st)
        if self.agent is not None:
            omega = decide_at_touchdown(self.agent, state, ctrl.pattern.omega_h_rad_s)
            if abs(omega - ctrl.pattern.omega_h_rad_s) > 1e-12:
                ctrl.set_pattern(apply_params(ctrl.pattern, {"omega_h_rad_s": omega}))
            self.log.add_decision(sim.episode_time_s, omega, self.agent.last_source, agent_state(state)[2])

    @property
    def last_observation(self) -> np.ndarray | None:
        """The agent's state vector at the last touch-down (theta_P, V_P, f_t in its class)."""
        return None if self.last_state is None else agent_state(self.last_state)

    def finish(self, fell: bool) -> None:
        """The episode ended: a fall closes the last decision as a failure."""
        if self.agent is not None and fell:
            self.agent.learn(StepSummary(), None, fell=True)


def agent_state(state: StrideState) -> np.ndarray:
    """The agent's state vector (5.1.1): theta_P, V_P and f_t in its force class."""
    return np.array([state.theta_p_rad, state.v_p_mps, force_class(state.push_force_n)])


def decide_at_touchdown(agent: StrideAgent, state: StrideState, omega_now_rad_s: float) -> float:
    """A touch-down's work, in process and in ``/tfs_stride_agent``: the step just ended closes the
    last decision (eq 5.1, with this state to bootstrap from), and omega_h for the next step."""
    vector = agent_state(state)
    ok = not agent.step_failed(state.step) if state.step.ticks else True
    agent.learn(state.step, vector, fell=False)
    return agent.decide(vector, omega_now_rad_s, ok)


def run_with_agent(robot: RobotSpec, pattern: TfsPattern, agent: StrideAgent | None, v0: float,
                   duration_s: float, pushes: list[Push], posture: PushPosture | None = None,
                   stiffness: PushStiffness | None = None, **episode: Any) -> tuple[EpisodeResult, AgentLog]:
    """One in-process episode on flat ground with the agent (None: the baseline, still logged)."""
    hook = StrideAgentHook(agent, robot, posture=posture, stiffness=stiffness)
    res = run_episode(robot, parse_terrain("flat"), pattern, v0, duration_s, pushes, tick_hook=hook, **episode)
    hook.finish(res.fell)
    return res, hook.log


POLICIES_DIR = Path(__file__).resolve().parent / "policies"  # the shipped, trained policies


def shipped_stride_policy(robot_name: str, pattern_name: str) -> Path:
    return POLICIES_DIR / f"{robot_name}_{pattern_name}_stride.npz"


def load_stride_policy(policy: str | Path | None, robot: RobotSpec, pattern_name: str) -> tuple[StrideAgent, Path]:
    """The agent of a policy file (None: the shipped one for the robot and pattern), learning off.
    ValueError in one line when the file is missing, corrupt, or made for another robot or pattern."""
    path = Path(policy) if policy is not None else shipped_stride_policy(robot.name, pattern_name)
    if policy is None and not path.exists():
        raise ValueError(f"no shipped stride policy for robot {robot.name}, pattern {pattern_name} ({path.name}): "
                         "train one with `tfs train stride` and pass --policy")
    agent = StrideAgent.load(path, robot)
    if agent.pattern is not None and agent.pattern != pattern_name:
        raise ValueError(f"policy {path}: learnt on pattern {agent.pattern!r}, not {pattern_name!r}")
    return agent, path

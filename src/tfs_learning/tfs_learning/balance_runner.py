"""The frontal balance agent inside an in-process 3D walking episode (the engine of ``tfs walk``).

``BalanceAgentHook`` is the episode's per-tick hook. At each touch-down it reads the robot's
rolling state (``rolling_state``, sensed), closes the agent's last decision with it, and sets the
next step's frontal reference on the controller (what the node does through
``/tfs_pattern_gen``'s parameters): strategy c1, eq 6.11 with c1 + d c1 and R1
from continuity; strategy phi, the damping reference's phi (eq 7.1). Ground truth (the CoM's
lateral offset and velocity against the stance ankle) is read only into the log, for the
action-against-U figure (figs 6.12, 7.7).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mujoco_bridge.core.robot import FEET, RobotSpec
from mujoco_bridge.core.sim import BipedSim, SensorReading
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.imu import roll_from_quaternion
from tfs_controller.core.lateral_damping import CoMModel
from tfs_controller.core.walking import WalkingController
from tfs_controller.episode import Episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_learning.core.balance_agent import BalanceAgent
from tfs_pattern_gen.core.frontal import FrontalPattern
from tfs_pattern_gen.core.tfs import TfsPattern

TARGET_STEPS = 50  # the thesis's goal: 50 steps of stable walking (6.3.1, 7.2)
POLICIES_DIR = Path(__file__).resolve().parent / "policies"  # the shipped, trained policies


def rolling_state(model: CoMModel, s: SensorReading, stance: int) -> tuple[float, float]:
    """The rolling state of 6.3.1 at a touch-down from a sensor reading (CoMModel.rolling_state:
    encoders and IMU; the controller node puts the same values on /gait_events)."""
    x, y, z, w = (float(v) for v in s.imu_orientation_xyzw)
    gyro = (float(s.imu_angular_velocity_rad_s[0]), float(s.imu_angular_velocity_rad_s[1]),
            float(s.imu_angular_velocity_rad_s[2]))
    return model.rolling_state([float(v) for v in s.joint_position_rad], [float(v) for v in s.joint_velocity_rad_s],
                               roll_from_quaternion(x, y, z, w), gyro, stance)


def with_c1_offset(basic: FrontalPattern, d_c1: float) -> FrontalPattern:
    """Eq 6.11 with c1 moved by ``d_c1`` and R1 from continuity, c2 and R2 kept (6.3.1, fig. 6.6)."""
    if basic.halves is None:
        raise ValueError("the c1 strategy needs a basic frontal pattern in eq 6.11's form (c1, R1, c2)")
    return basic.with_c1(basic.halves[0] + d_c1)


def frontal_for_action(basic: FrontalPattern, strategy: str, action: float) -> Any:
    """The frontal reference of a step governed by ``action``: d c1 (a FrontalPattern), or phi in
    m/s (the basic pattern's DampingPattern with that phi, eq 7.1)."""
    if strategy == "c1":
        return with_c1_offset(basic, action)
    if basic.damping is None:
        raise ValueError("the phi strategy needs a damping frontal pattern (frontal: damping: ...)")
    return basic.damping.with_phi(action)


def frontal_parameter(basic: Any, strategy: str, action: float) -> tuple[str, float]:
    """The /tfs_pattern_gen parameter and value that set ``frontal_for_action``'s reference in a
    graph (pattern_gen_params.BALANCE_PARAMS): c1 itself (the basic c1 plus d c1), or phi."""
    if strategy == "c1":
        if basic.halves is None:
            raise ValueError("the c1 strategy needs a basic frontal pattern in eq 6.11's form (c1, R1, c2)")
        return "frontal_c1_rad", float(basic.halves[0] + action)
    return "frontal_phi_m_s", float(action)


@dataclass
class Stage:
    """A basic pattern of variable-speed walking (thesis 6.4, 7.3) from its ``at_step``-th touch-down:
    the sagittal pattern (its omega_h, R_I, R_II), the basic frontal reference, the stage's own
    agent (one CMAC per basic pattern; None: the basic pattern unadjusted)."""

    at_step: int
    name: str
    pattern: TfsPattern
    basic: Any
    agent: BalanceAgent | None = None
    # What a graph's /tfs_pattern_gen is set to for it: basic_pattern (the file) and the file's online values
    parameters: dict[str, float | str] = field(default_factory=dict)


class StageQueue:
    """The speed stages still to come, in step order: the one due at a touch-down count, once."""

    def __init__(self, stages: tuple[Stage, ...] | list[Stage] = ()) -> None:
        self._stages = sorted(stages, key=lambda st: st.at_step)

    def due(self, touchdowns: int) -> Stage | None:
        """The stage that takes over at this touch-down, taken off the queue (None: no change)."""
        stage = None
        while self._stages and self._stages[0].at_step <= touchdowns:
            stage = self._stages.pop(0)
        return stage

    def agents(self) -> list[BalanceAgent]:
        """The agents of the stages to come."""
        return [st.agent for st in self._stages if st.agent is not None]


@dataclass
class BalanceLog:
    t_s: list[float] = field(default_factory=list)  # decision times (touch-downs)
    theta_rad: list[float] = field(default_factory=list)  # sensed rolling state at the touch-down
    theta_dot_rad_s: list[float] = field(default_factory=list)
    action: list[float] = field(default_factory=list)
    lateral_offset_m: list[float] = field(default_factory=list)  # ground truth, for the report only
    lateral_velocity_m_s: list[float] = field(default_factory=list)
    stage: list[str] = field(default_factory=list)  # the basic pattern each decision was made for
    stage_starts: list[tuple[float, int, str]] = field(default_factory=list)  # (t, touch-down, pattern)


def lateral_truth(sim: BipedSim, stance: int) -> tuple[float, float]:
    """CoM offset from the stance ankle toward the midline and velocity toward the stance foot
    (ground truth; frontal_search's measure)."""
    ankle = sim.data.xanchor[sim.model.joint(f"{FEET[stance]}_ankle").id]
    truth = sim.ground_truth()
    side = 1.0 if stance == 0 else -1.0
    return (side * (float(ankle[1]) - float(truth.com_position_m[1])),
            side * float(truth.trunk_linear_velocity_m_s[1]))


class BalanceAgentHook:
    """Per-tick hook of an episode driving a ``BalanceAgent`` (None: the basic pattern, logged)."""

    def __init__(self, agent: BalanceAgent | None, basic: Any, robot: RobotSpec, strategy: str = "c1",
                 stages: tuple[Stage, ...] | list[Stage] = (), name: str = "") -> None:
        self.agent = agent
        self.basic = basic
        self.model = CoMModel.for_robot(robot)
        self.strategy = agent.config.strategy if agent is not None else strategy
        self.log = BalanceLog()
        self.policy: str | None = None  # the file the agent came from, when it did
        self.stage_name = name or (agent.pattern if agent is not None else "")
        self._stages = StageQueue(stages)
        self._touchdowns = 0

    def _enter(self, stage: Stage, ctrl: WalkingController, t_s: float) -> None:
        """Switch to the next basic pattern at this touch-down (phase kept): its sagittal pattern, its
        frontal reference and its agent. The decision of the stage before was closed already."""
        ctrl.set_pattern(stage.pattern)
        ctrl.set_frontal(stage.basic)  # type: ignore[attr-defined]
        self.basic, self.agent, self.stage_name = stage.basic, stage.agent, stage.name
        self.log.stage_starts.append((t_s, self._touchdowns, stage.name))

    def __call__(self, sim: BipedSim, s: SensorReading, ctrl: WalkingController) -> None:
        if ctrl.support.touchdowns == self._touchdowns:
            return
        self._touchdowns = ctrl.support.touchdowns
        theta, theta_dot = rolling_state(self.model, s, ctrl.stance)
        log = self.log
        log.t_s.append(sim.episode_time_s)
        log.theta_rad.append(theta)
        log.theta_dot_rad_s.append(theta_dot)
        p0, vy = lateral_truth(sim, ctrl.stance)
        log.lateral_offset_m.append(p0)
        log.lateral_velocity_m_s.append(vy)
        if self.agent is not None:  # the last step's outcome, against the pattern it was walked for
            self.agent.learn(self.agent.error_state(theta, theta_dot), fell=False)
        stage = self._stages.due(self._touchdowns)
        if stage is not None:
            self._enter(stage, ctrl, sim.episode_time_s)
        log.stage.append(self.stage_name)
        if self.agent is None:
            log.action.append(0.0)
            return
        state = self.agent.error_state(theta, theta_dot)
        action = self.agent.decide(state)
        log.action.append(action)
        ctrl.set_frontal(frontal_for_action(self.basic, self.strategy, action))  # type: ignore[attr-defined]

    def finish(self, fell: bool) -> None:
        """The episode ended: a fall closes the last decision as a failure."""
        if self.agent is not None:
            if fell:
                self.agent.learn(None, fell=True)
            else:
                self.agent.drop_pending()


@dataclass
class BalanceTrial:
    steps: int  # touch-downs before the fall (or the horizon)
    time_walked_s: float
    fell: bool
    fall_reason: str | None
    log: BalanceLog


def run_balance_trial(robot: RobotSpec, pattern: TfsPattern, basic: Any, agent: BalanceAgent | None, v0: float,
                      lateral: LateralStart | None = None, max_steps: int | None = TARGET_STEPS,
                      max_duration_s: float | None = None, strategy: str = "c1",
                      heading_gain: float = 0.0, stages: tuple[Stage, ...] | list[Stage] = (),
                      name: str = "", gait_log: Any = None) -> BalanceTrial:
    """Walk from the touch-down start until a fall, ``max_steps`` touch-downs (None: no limit) or
    ``max_duration_s`` (``heading_gain``: the controller's heading hold, ``WalkingController3D``;
    ``stages``: a variable-speed scenario's later basic patterns, ``name`` the first's;
    ``gait_log``: a ``gait_summary.GaitLog`` also fed every tick, for the walk's summary)."""
    if max_duration_s is not None:
        duration = max_duration_s
    elif max_steps is not None:
        duration = 2.0 * math.pi / pattern.omega_h_rad_s * (max_steps + 2)
    else:
        raise ValueError("run_balance_trial needs max_steps or max_duration_s")
    hook = BalanceAgentHook(agent, basic, robot, strategy, stages, name)

    def both(sim: BipedSim, s: SensorReading, ctrl: WalkingController) -> None:
        gait_log.on_tick(sim, s, ctrl)  # first, as tfs walk's: the tick's state before the agent acts
        hook(sim, s, ctrl)

    ep = Episode(robot, parse_terrain("flat"), pattern, v0, duration, gains=None, frontal=basic, lateral=lateral,
                 tick_hook=hook if gait_log is None else both, heading_gain=heading_gain)
    try:
        while ep.tick():
            if max_steps is not None and ep.ctrl.support.touchdowns >= max_steps:
                break
    finally:
        res = ep.close()
    fell = res.fell or res.diverged is not None
    hook.finish(fell)
    return BalanceTrial(ep.ctrl.support.touchdowns, ep.sim.episode_time_s, fell, res.fall_reason or res.diverged,
                        hook.log)


def measure_target(robot: RobotSpec, pattern: TfsPattern, basic: Any, v0: float,
                   lateral: LateralStart | None = None, strategy: str = "c1",
                   heading_gain: float = 0.0) -> tuple[float, float]:
    """(theta_b, theta_dot_b): the basic pattern's own touch-down state, the mean over its unadjusted
    walk's touch-downs (the last one before a fall left out: the fall has begun there)."""
    trial = run_balance_trial(robot, pattern, basic, None, v0, lateral, strategy=strategy, heading_gain=heading_gain)
    th, thd = trial.log.theta_rad, trial.log.theta_dot_rad_s
    if trial.fell and len(th) > 2:
        th, thd = th[:-1], thd[:-1]
    if not th:
        raise ValueError("the basic pattern never reaches a touch-down: it cannot give the agent a target")
    return float(np.mean(th)), float(np.mean(thd))


def strategy_of(frontal: Any) -> str:
    """The strategy a basic frontal reference is made for: eq 6.11's halves, c1; a damping one, phi."""
    if getattr(frontal, "damping", None) is not None:
        return "phi"
    if getattr(frontal, "halves", None) is not None:
        return "c1"
    raise ValueError("the pattern's frontal reference has neither eq 6.11's (c1, R1, c2) nor a damping "
                     "reference: no balance agent can drive it")


@dataclass(frozen=True)
class LoadedPolicy:
    agent: BalanceAgent
    basic: Any  # the pattern's basic frontal reference (FrontalPattern)
    robot: RobotSpec
    strategy: str
    path: Path


def load_balance_policy(policy: str | Path | None, robot_name: str, pattern_name: str) -> LoadedPolicy:
    """The policy (None: the shipped one for the robot and the pattern's strategy), learning off,
    with what it drives. ValueError (one line) when it does not fit the robot, strategy or pattern."""
    from mujoco_bridge.core.robot import load_robot
    from tfs_pattern_gen.core.pattern_file import load_pattern

    robot, pf = load_robot(robot_name), load_pattern(pattern_name)
    strategy = strategy_of(pf.frontal)
    path = Path(policy) if policy is not None else POLICIES_DIR / f"{robot.name}_{pf.name}_{strategy}.npz"
    if policy is None and not path.exists():
        raise ValueError(f"no shipped balance policy for robot {robot.name}, pattern {pf.name}, strategy "
                         f"{strategy} ({path.name}): train one with `tfs train balance` and pass --policy")
    agent = BalanceAgent.load(path, robot.name, strategy)
    if agent.pattern != pf.name:
        raise ValueError(f"policy {path}: learnt on pattern {agent.pattern!r}, not {pf.name!r}")
    return LoadedPolicy(agent, pf.frontal, robot, strategy, path)


def policy_file(directory: Path, robot_name: str, pattern_name: str, strategy: str) -> Path:
    """Where a policy for the robot, pattern and strategy lives in a policy directory."""
    return directory / f"{robot_name}_{pattern_name}_{strategy}.npz"


def scenario_policy_dir(scenario_name: str) -> Path:
    """The shipped policies of a variable-speed scenario, trained in it (``tfs train balance --scenario``)."""
    return POLICIES_DIR / scenario_name


def scenario_policies(policy: str | None, scenario_name: str, robot_name: str,
                      pattern_name: str) -> tuple[Path | None, Path | None]:
    """(first pattern's policy, policy directory) of a variable-speed scenario's walk: ``policy``, a
    directory; by default the scenario's shipped one; (None, None) without either: each pattern's
    shipped policy. ValueError (one line) for a --policy that is no directory."""
    from tfs_pattern_gen.core.pattern_file import load_pattern

    directory = Path(policy) if policy else scenario_policy_dir(scenario_name)
    if not directory.is_dir():
        if policy:
            raise ValueError(f"--policy {policy}: a scenario with speed_stages takes a directory of policies "
                             "(tfs train balance --scenario ... --out DIR)")
        return None, None
    pf = load_pattern(pattern_name)
    return policy_file(directory, robot_name, pf.name, strategy_of(pf.frontal)), directory


def load_stages(robot_name: str, strategy: str, stages: Any, agents: bool,
                policy_dir: Path | None = None) -> list[Stage]:
    """The later basic patterns of a variable-speed scenario (``Scenario.speed_stages``), each with its
    policy when ``agents`` (one CMAC per basic pattern, thesis 6.4, 7.3): from ``policy_dir`` (a
    scenario's own, trained in it), else the pattern's shipped one. ValueError (one line) for a
    pattern of another strategy or without a policy."""
    from tfs_pattern_gen.core.pattern_file import load_pattern, online_values

    out = []
    for st in stages:
        pf = load_pattern(st.pattern)
        if strategy_of(pf.frontal) != strategy:
            raise ValueError(f"speed stage at step {st.at_step}: pattern {pf.name} is for strategy "
                             f"{strategy_of(pf.frontal)}, the walk's is {strategy}")
        policy = None if policy_dir is None else policy_file(policy_dir, robot_name, pf.name, strategy)
        agent = load_balance_policy(policy, robot_name, st.pattern).agent if agents else None
        params: dict[str, float | str] = {"basic_pattern": st.pattern, **online_values(pf)}
        out.append(Stage(st.at_step, pf.name, pf.pattern, pf.frontal, agent, params))
    return out


def stages_text(stages: Any) -> str:
    """``Scenario.speed_stages`` as /tfs_balance_agent's ``speed_stages`` parameter: ``STEP:PATTERN,...``."""
    return ",".join(f"{st.at_step}:{st.pattern}" for st in stages)


def parse_stages_text(text: str) -> tuple[Any, ...]:
    """The reverse of ``stages_text``, validated as a scenario's ``speed_stages``; ValueError
    (ConfigError, one line) for a malformed entry."""
    from mujoco_bridge.core.scenario import speed_stages_from

    items = []
    for item in filter(None, (t.strip() for t in text.split(","))):
        step, sep, pattern = item.partition(":")
        items.append({"at_step": int(step) if step.strip().isdigit() else step, "pattern": pattern.strip()} if sep
                     else item)
    return speed_stages_from(items, "speed_stages")


def hook_from_policy(policy: str | Path | None, robot_name: str, pattern_name: str,
                     stages: Any = (), policy_dir: Path | None = None) -> BalanceAgentHook:
    """The hook ``tfs walk --agent balance`` runs in process (load_balance_policy), with a
    variable-speed scenario's ``stages`` (load_stages) after the first pattern, their policies
    from ``policy_dir`` when given."""
    loaded = load_balance_policy(policy, robot_name, pattern_name)
    hook = BalanceAgentHook(loaded.agent, loaded.basic, loaded.robot, loaded.strategy,
                            load_stages(robot_name, loaded.strategy, stages, agents=True, policy_dir=policy_dir))
    hook.policy = str(loaded.path)
    return hook


def unadjusted_stages_hook(robot_name: str, pattern_name: str, stages: Any) -> BalanceAgentHook:
    """A variable-speed scenario without an agent (``tfs walk --no-agent``): each basic pattern
    unadjusted from its step, the baseline."""
    from mujoco_bridge.core.robot import load_robot
    from tfs_pattern_gen.core.pattern_file import load_pattern

    pf = load_pattern(pattern_name)
    strategy = strategy_of(pf.frontal)
    return BalanceAgentHook(None, pf.frontal, load_robot(robot_name), strategy,
                            load_stages(robot_name, strategy, stages, agents=False), name=pf.name)

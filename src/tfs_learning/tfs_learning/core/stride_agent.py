"""The stride-frequency agent (thesis 5.1.1): omega_h chosen at every touch-down under pushes.

Pure core: the in-process runner (``tfs_learning.stride_runner``) and the ROS node feed it the
same sensed quantities; it returns the stride frequency to set.

- **State** (at a touch-down): theta_P = atan(X / H), X the trunk CG ahead of the new stance
  ankle and H the hip's height above it (joint encoders and IMU pitch); V_P, the centre of
  mass's forward speed (encoders, gyro); f_t, the push-force observer's estimate
  (``tfs_controller.core.push_force``; the step's record and this state come from
  ``tfs_controller.core.stride_sensing``). Never ground truth.
- **Action**: omega_h from ``{0.001 n : 2.9 <= 0.001 n <= 7.0}`` (table 5.2), a CMAC input of
  width 0.1 rad/s.
- **Reward** (eq 5.1), for the step the action governed: ``k (C - |omega_h - omega_nominal|)``
  when the step met every constraint, else ``-k_e |E| - k_tau tau_q``, with E the CG's
  deviation from the basic pattern (X against X of the pattern's own joint angles at the same
  phase, RMS over the step) and tau_q the torque beyond the limit on the sum of |joint torques|;
  the stance foot's rotation is the third constraint. A fall is a failure with reward
  ``fall_reward`` and ends the episode (no bootstrap, fig. 3.5).
- **Momentum estimation** (eqs 5.2-5.5): the push's momentum ``f_t dt`` over one step gives the
  CG's velocity change ``dv`` through the effective mass of eqs 5.3-5.4, and
  ``d omega_h = pi dv / S``. It is used when the best Q-value is below ``q_threshold`` (states
  the agent knows to be bad), and it breaks ties among equally valued actions (every untried
  action is equally optimistic): the tried-first action is the one nearest to it.
- **Recovery**: when no push is sensed (``|f_t| < push_sensed_n``) and the last step met every
  constraint, omega_h goes back linearly, ``recovery_rad_s_per_step`` per step, to nominal.

Our readings where 5.1 is silent or self-contradictory (the text's |E| < 0.05 m and 0.5 deg
against table 5.2's 0.01 rad and 0.09 rad/s) are in ``StrideAgentConfig``'s comments.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mujoco_bridge.core.robot import RobotSpec
from tfs_controller.core.stride_sensing import StepSummary
from tfs_learning.core.policy_file import read_policy, save_policy
from tfs_learning.core.qlearning import QConfig, QLearner

CONFIG_FILE = Path(__file__).resolve().parent.parent / "config" / "stride_agent.yaml"


@dataclass(frozen=True)
class StrideAgentConfig:
    omega_min_rad_s: float = 2.9  # table 5.2's action set
    omega_max_rad_s: float = 7.0
    omega_step_rad_s: float = 0.001
    width_theta_p_rad: float = 0.02  # table 5.2 (printed "0.02 m": theta_P is an angle)
    width_v_p_mps: float = 0.1
    width_f_t_n: float = 0.1
    width_omega_rad_s: float = 0.1
    layers: int = 128
    alpha: float = 0.25
    gamma: float = 0.5
    reward_k: float = 1.0  # eq 5.1 k, C, k_e, k_tau
    reward_c: float = 2.0
    reward_k_e_per_m: float = 20.0
    reward_k_tau_per_nm: float = 0.01
    fall_reward: float = -10.0
    q_init: float = 4.0  # optimistic: above k C / (1 - gamma), the most any state can return
    q_threshold: float = -1.0  # best Q below this: momentum estimation decides
    e_max_m: float = 0.05  # |E| RMS over the step (5.1.1's |E| < 0.05 m)
    torque_sum_max_nm: float = 400.0  # sum of |joint torques| at every tick
    foot_rotation_max_rad: float = math.radians(0.5)  # median |stance sole pitch| over the step
    push_sensed_n: float = 5.0
    # Eq 5.2's dt, "the time-step for stride-frequency update": with a whole step (0.7 s) a
    # 20 N push asks for +3.7 rad/s, beyond table 5.1's range; 0.1 s asks for +0.5.
    momentum_dt_s: float = 0.1
    recovery_rad_s_per_step: float = 0.15
    table_size: int = 1 << 20

    @classmethod
    def from_yaml(cls, path: Path | str = CONFIG_FILE) -> StrideAgentConfig:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}
        known = {f for f in cls.__dataclass_fields__}
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"{path}: unknown stride-agent settings {sorted(unknown)}")
        return cls(**data)

    def actions(self) -> np.ndarray:
        n0 = round(self.omega_min_rad_s / self.omega_step_rad_s)
        n1 = round(self.omega_max_rad_s / self.omega_step_rad_s)
        return np.arange(n0, n1 + 1) * self.omega_step_rad_s


def step_failed(c: StrideAgentConfig, rec: StepSummary) -> bool:
    """The step broke a constraint of 5.1.1 (module docstring)."""
    return (rec.e_rms_m >= c.e_max_m or rec.torque_sum_max_nm >= c.torque_sum_max_nm
            or rec.foot_rotation_rad >= c.foot_rotation_max_rad)


def step_reward(c: StrideAgentConfig, rec: StepSummary, omega_rad_s: float, omega_nominal_rad_s: float) -> float:
    """Eq 5.1 for a step walked at ``omega_rad_s``."""
    if not step_failed(c, rec):
        return c.reward_k * (c.reward_c - abs(omega_rad_s - omega_nominal_rad_s))
    excess = max(rec.torque_sum_max_nm - c.torque_sum_max_nm, 0.0)
    return -c.reward_k_e_per_m * rec.e_rms_m - c.reward_k_tau_per_nm * excess


def effective_mass(robot: RobotSpec) -> float:
    """Eqs 5.2-5.4: the mass whose velocity change the push's momentum makes, link by link from
    the stance foot (dv_1 = 0), the stance shank (l2 / L) and thigh (l1 / L), the rest (1)."""
    l1, l2 = robot.thigh.length_m, robot.shank.length_m
    leg = l1 + l2
    return (robot.shank.mass_kg * l2 / leg + robot.thigh.mass_kg * l1 / leg
            + robot.trunk.mass_kg + robot.thigh.mass_kg + robot.shank.mass_kg + robot.foot.mass_kg)


def momentum_delta_omega(force_n: float, dt_s: float, step_length_m: float, robot: RobotSpec) -> float:
    """Eqs 5.2-5.5: ``d omega_h = pi dv / S`` with ``dv = f_t dt / M_eff``."""
    dv = force_n * dt_s / effective_mass(robot)
    return math.pi * dv / max(step_length_m, 1e-3)


class StrideAgent:
    """Decisions at touch-downs; ``learn`` closes the previous decision with its step's outcome."""

    def __init__(self, config: StrideAgentConfig, robot: RobotSpec, omega_nominal_rad_s: float,
                 step_length_m: float, seed: int = 0) -> None:
        self.config = config
        self.robot = robot
        self.omega_nominal = omega_nominal_rad_s
        self.step_length_m = step_length_m
        self.actions = config.actions()
        self.learner = QLearner(QConfig(
            state_widths=(config.width_theta_p_rad, config.width_v_p_mps, config.width_f_t_n),
            action_width=config.width_omega_rad_s, actions=tuple(self.actions), gamma=config.gamma,
            alpha=config.alpha, layers=config.layers, table_size=config.table_size, initial_q=config.q_init),
            seed=seed)
        self.learning = True
        self.pattern: str | None = None  # the basic pattern a loaded policy was learnt on (its header)
        self._pending: tuple[np.ndarray, int] | None = None
        self.last_source = "none"  # what decided the last action: q, momentum, recovery

    # --- reward and constraints -------------------------------------------------------------

    def step_failed(self, rec: StepSummary) -> bool:
        return step_failed(self.config, rec)

    def reward(self, rec: StepSummary, omega_rad_s: float) -> float:
        return step_reward(self.config, rec, omega_rad_s, self.omega_nominal)

    # --- decisions --------------------------------------------------------------------------

    def decide(self, state: np.ndarray, omega_now_rad_s: float, last_step_ok: bool) -> float:
        """omega_h for the step that starts now (state: theta_P, V_P, f_t)."""
        c = self.config
        force = float(state[2])
        # The basic pace plus the push's share (eqs 5.2-5.5), not the pace in force plus it: a
        # push held over several steps would otherwise add its share again at every step.
        suggestion = float(np.clip(self.omega_nominal + momentum_delta_omega(force, c.momentum_dt_s,
                                                                            self.step_length_m, self.robot),
                                   c.omega_min_rad_s, c.omega_max_rad_s))
        if abs(force) < c.push_sensed_n and last_step_ok:
            # Recovery (5.1.3): back to the basic pace, linearly.
            gap = self.omega_nominal - omega_now_rad_s
            omega = omega_now_rad_s + float(np.clip(gap, -c.recovery_rad_s_per_step, c.recovery_rad_s_per_step))
            self.last_source = "recovery"
        else:
            values = self.learner.q_values(state)
            best = float(values.max())
            if best < c.q_threshold:
                omega = suggestion
                self.last_source = "momentum"
            else:
                tied = np.flatnonzero(values >= best - 1e-9)
                omega = float(self.actions[tied[np.argmin(np.abs(self.actions[tied] - suggestion))]])
                self.last_source = "q"
        index = int(np.argmin(np.abs(self.actions - omega)))
        self._pending = (np.asarray(state, dtype=float).copy(), index)
        return float(self.actions[index])

    def learn(self, rec: StepSummary, next_state: np.ndarray | None, fell: bool) -> float | None:
        """Close the pending decision: reward of its step, bootstrap from ``next_state`` unless it
        failed (constraints broken or a fall: fig. 3.5's failure update)."""
        if self._pending is None or not self.learning:
            self._pending = None
            return None
        state, index = self._pending
        self._pending = None
        if fell:
            return self.learner.update(state, index, self.config.fall_reward, None, failed=True)
        failed = self.step_failed(rec)
        r = self.reward(rec, float(self.actions[index]))
        return self.learner.update(state, index, r, None if failed else next_state, failed=failed)

    def learn_cancelled(self) -> None:
        """Drop the open decision unlearnt (a run that ends without its step's outcome)."""
        self._pending = None

    # --- policy files -----------------------------------------------------------------------

    def save(self, path: Path | str, meta: dict[str, Any]) -> None:
        header = {"robot": self.robot.name, "omega_nominal_rad_s": self.omega_nominal,
                  "step_length_m": self.step_length_m, "config": asdict(self.config), **meta}
        save_policy(path, self.learner.q, header)

    @classmethod
    def load(cls, path: Path | str, robot: RobotSpec, seed: int = 0) -> StrideAgent:
        """A trained agent; ValueError naming the file when it is missing, corrupt or for another robot."""
        p = Path(path)
        header, state = read_policy(p)
        if not isinstance(header, dict) or header.get("robot") != robot.name:
            got = header.get("robot") if isinstance(header, dict) else None
            raise ValueError(f"policy {p}: made for robot {got!r}, not {robot.name!r}")
        try:
            agent = cls(StrideAgentConfig(**dict(header["config"])), robot, float(header["omega_nominal_rad_s"]),
                        float(header["step_length_m"]), seed)
            agent.learner.q.load_state_dict(state)
        except (KeyError, TypeError, ValueError) as err:
            raise ValueError(f"policy {p}: not a stride-agent policy ({type(err).__name__}: {err})") from err
        agent.learning = False
        pattern = header.get("pattern")
        agent.pattern = None if pattern is None else str(pattern)
        return agent

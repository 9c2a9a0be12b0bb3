"""The frontal balance agents (thesis 6.3.1, strategy 1: c1; 7.1-7.2, strategy 2: phi).

Pure core: the in-process hook (``tfs_learning.balance_runner``) and the node feed it the same
sensed quantities at each touch-down; it returns the frontal parameter for the step that starts.

- **State** (at a touch-down): ``(d theta, d theta_dot)``, the robot's rolling position and
  velocity, the roll of fig. 6.5's one-link model (ankle to whole-body CoM) sensed through the
  encoders and the IMU (``balance_runner.rolling_state``), minus the basic pattern's
  ``theta_b``, ``theta_dot_b`` (6.3.1: "the basic walking pattern's initial rolling position
  and velocity"; ``target``, measured on the basic pattern's own walk, see ``balance_runner``).
  The stance hip roll, the other reading of "rolling position", predicts the next touch-down's
  rate far worse here (random-action steps of hoap1_basic, README).
- **Action**: strategy c1, ``d c1`` from ``{0.001 n : -0.02 <= 0.001 n <= 0.02}`` added to the
  basic c1, R1 from eq 6.11's continuity (table 6.2); strategy phi, ``phi`` from
  ``{0.001 n : -0.05 <= 0.001 n <= 0.05}`` (table 7.1). The action is a CMAC input with its own width.
- **Reward**, myopic (gamma = 0): ``-E``, ``E = d theta^2 + r1 d theta_dot^2`` (eq 6.12) at the
  next touch-down when both errors are inside their bounds, else ``R_f`` (eq 6.13); a fall is a
  failure with ``R_f`` too, terminal (fig. 3.5).
- Exploration is passive: Q starts at 0, above every reward (all are <= 0), so untried actions
  are tried first; ties are broken by the learner's seeded generator.
- With learning off (a trained policy walking), optimism would still send the greedy choice to
  untried actions, exploring with nothing to learn from it. So a learning-off agent picks the
  best action among those experience has reached (at least ``known_fraction`` of their CMAC
  fields trained), and where it knows none, the basic pattern's own action (d c1 0, or the
  damping reference's phi: ``basic_action_of``). With ``off_rule`` "basic_unless_better" it keeps
  the basic action unless the basic action is itself known there and another known one pays more:
  where the basic action was never tried, a known action's Q says nothing about whether it beats
  it (a policy's learning-off falls came from such choices, README).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from tfs_learning.core.policy_file import read_policy, save_policy
from tfs_learning.core.qlearning import QConfig, QLearner

CONFIG_FILE = Path(__file__).resolve().parent.parent / "config" / "balance_agent.yaml"
STRATEGIES = ("c1", "phi")
OFF_RULES = ("best_known", "basic_unless_better")  # learning off: BalanceAgent.decide


@dataclass(frozen=True)
class BalanceAgentConfig:
    strategy: str = "c1"
    action_step: float = 0.001
    action_max: float = 0.02  # |action| bound: 0.02 for c1 (table 6.2), 0.05 for phi (table 7.1)
    # Table 6.2's widths (its "0.02 m" and "0.01 m" are printed with the wrong unit: d theta is an
    # angle, d c1 an angle offset).
    width_theta_rad: float = 0.02
    width_theta_dot_rad_s: float = 0.2
    width_action: float = 0.01
    layers: int = 128
    alpha: float = 0.25
    r1: float = 2.5  # eq 6.12's weight
    # Eq 6.13's bounds. The thesis's (0.01 rad, 0.2 rad/s) came from its pre-learning search on
    # its robot; ours come from the same search on ours (``tfs train balance --prelearn``).
    bound_theta_rad: float = 0.05
    bound_theta_dot_rad_s: float = 0.4
    fail_reward: float = -5.0  # R_f: below any -E inside the bounds (at most 0.05^2 + 2.5 0.4^2 = 0.40)
    known_fraction: float = 0.95  # learning off: an action counts as known when this much of it is trained
    # Q of an untried action. 0 is above every reward (all are <= 0): fully optimistic, every action
    # is tried in every state cell. Below 0 it is satisficing: an action known to pay more than
    # q_init is kept, and untried ones are tried only where every known one pays less.
    q_init: float = 0.0
    table_size: int = 1 << 18
    off_rule: str = "best_known"  # learning off: the module docstring's two rules (OFF_RULES)

    def __post_init__(self) -> None:
        if self.strategy not in STRATEGIES:
            raise ValueError(f"balance agent strategy {self.strategy!r}: must be one of {', '.join(STRATEGIES)}")
        if self.off_rule not in OFF_RULES:
            raise ValueError(f"balance agent off_rule {self.off_rule!r}: must be one of {', '.join(OFF_RULES)}")
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name not in ("strategy", "off_rule") and not (isinstance(v, int | float) and math.isfinite(v)):
                raise ValueError(f"balance agent {f.name} = {v!r}: must be a finite number")
        for name in ("action_step", "action_max", "width_theta_rad", "width_theta_dot_rad_s", "width_action",
                     "bound_theta_rad", "bound_theta_dot_rad_s", "r1"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"balance agent {name} = {getattr(self, name)}: must be > 0")
        if self.fail_reward >= 0.0:
            raise ValueError(f"balance agent fail_reward = {self.fail_reward}: must be < 0 (a penalty)")

    @classmethod
    def for_strategy(cls, strategy: str, path: Path | str | None = None) -> BalanceAgentConfig:
        """The package's (or ``path``'s) YAML, its ``common`` section then the strategy's."""
        data = yaml.safe_load(Path(path or CONFIG_FILE).read_text(encoding="utf-8")) or {}
        if not isinstance(data, dict):
            raise ValueError(f"balance agent config {path or CONFIG_FILE}: expected a mapping")
        merged = {**(data.get("common") or {}), **(data.get(strategy) or {})}
        known = {f.name for f in fields(cls)}
        unknown = set(merged) - known
        if unknown:
            raise ValueError(f"balance agent config {path or CONFIG_FILE}: unknown keys {sorted(unknown)}")
        return cls(strategy=strategy, **{k: v for k, v in merged.items() if k != "strategy"})

    def actions(self) -> np.ndarray:
        n = round(self.action_max / self.action_step)
        return np.round(np.arange(-n, n + 1) * self.action_step, 9)


def basic_action_of(strategy: str, basic: Any) -> float:
    """The action that leaves a basic frontal reference as it is: d c1 0, or its damping phi."""
    return float(basic.damping.phi_m_s) if strategy == "phi" and getattr(basic, "damping", None) is not None else 0.0


def dynamics_error(c: BalanceAgentConfig, d_theta: float, d_theta_dot: float) -> float:
    """E of eq 6.12."""
    return d_theta * d_theta + c.r1 * d_theta_dot * d_theta_dot


def step_reward(c: BalanceAgentConfig, d_theta: float, d_theta_dot: float) -> float:
    """Eq 6.13: -E inside the bounds, R_f outside."""
    if abs(d_theta) < c.bound_theta_rad and abs(d_theta_dot) < c.bound_theta_dot_rad_s:
        return -dynamics_error(c, d_theta, d_theta_dot)
    return c.fail_reward


class BalanceAgent:
    """Decisions at touch-downs; ``learn`` closes the previous one with the next touch-down's state."""

    def __init__(self, config: BalanceAgentConfig, robot: str, pattern: str, target: tuple[float, float],
                 seed: int = 0, basic_action: float = 0.0) -> None:
        self.config = config
        self.robot = robot
        self.pattern = pattern
        self.target = (float(target[0]), float(target[1]))
        self.actions = config.actions()
        # The basic pattern's own action: d c1 0, or the damping reference's phi (basic_action_of)
        self.basic_index = int(np.argmin(np.abs(self.actions - basic_action)))
        self.learner = QLearner(QConfig(
            state_widths=(config.width_theta_rad, config.width_theta_dot_rad_s), action_width=config.width_action,
            actions=tuple(self.actions), gamma=0.0, alpha=config.alpha, layers=config.layers,
            table_size=config.table_size, initial_q=config.q_init), seed=seed)
        self.learning = True
        self.heading_gain = 0.0  # the controller's heading hold it was trained with (its policy file's)
        self._pending: tuple[np.ndarray, int] | None = None

    def error_state(self, theta_rad: float, theta_dot_rad_s: float) -> np.ndarray:
        """(d theta, d theta_dot) against the basic pattern's touch-down state."""
        return np.array([theta_rad - self.target[0], theta_dot_rad_s - self.target[1]])

    def decide(self, state: np.ndarray) -> float:
        """The action (d c1 or phi) for the step that starts now (module docstring)."""
        if self.learning:
            index, _ = self.learner.greedy(state)
        else:
            known = self.learner.trained_fraction(state) >= self.config.known_fraction
            basic = self.basic_index
            if self.config.off_rule == "basic_unless_better" and not known[basic]:
                index = basic
            elif known.any():
                values = np.where(known, self.learner.q_values(state), -np.inf)
                index = int(np.argmax(values))
            else:
                index = basic
        self._pending = (np.asarray(state, dtype=float).copy(), index)
        return float(self.actions[index])

    def drop_pending(self) -> None:
        """Forget the open decision: its step was cut off (the episode's horizon), no outcome to learn."""
        self._pending = None

    def learn(self, next_state: np.ndarray | None, fell: bool) -> float | None:
        """Close the pending decision: eq 6.13 from the state it led to (None and ``fell``: R_f)."""
        if self._pending is None or not self.learning:
            self._pending = None
            return None
        state, index = self._pending
        self._pending = None
        if fell or next_state is None:
            return self.learner.update(state, index, self.config.fail_reward, None, failed=True)
        r = step_reward(self.config, float(next_state[0]), float(next_state[1]))
        return self.learner.update(state, index, r, None, failed=True)  # gamma 0: nothing to bootstrap

    # --- policy files -----------------------------------------------------------------------

    def save(self, path: Path | str, meta: dict[str, Any]) -> None:
        header = {"agent": "balance", "robot": self.robot, "pattern": self.pattern,
                  "target": list(self.target), "config": asdict(self.config),
                  "basic_action": float(self.actions[self.basic_index]), **meta}
        save_policy(path, self.learner.q, header)

    @classmethod
    def load(cls, path: Path | str, robot: str, strategy: str | None = None, seed: int = 0) -> BalanceAgent:
        """A trained agent; ValueError (one line, naming the file) when it is missing, corrupt, not a
        balance policy, for another robot or for another strategy."""
        p = Path(path)
        header, state = read_policy(p)
        if not isinstance(header, dict) or header.get("agent") != "balance":
            raise ValueError(f"policy {p}: not a balance agent's policy")
        if header.get("robot") != robot:
            raise ValueError(f"policy {p}: made for robot {header.get('robot')!r}, not {robot!r}")
        config = BalanceAgentConfig(**header["config"])
        if strategy is not None and config.strategy != strategy:
            raise ValueError(f"policy {p}: learnt strategy {config.strategy!r}, not {strategy!r}")
        agent = cls(config, robot, str(header.get("pattern")), tuple(header["target"]), seed,  # type: ignore[arg-type]
                    float(header.get("basic_action", 0.0)))  # policies from before it: 0
        agent.learner.q.load_state_dict(state)
        agent.learning = False
        agent.heading_gain = float(header.get("heading_gain", 0.0))  # policies from before it: eq 6.7
        return agent

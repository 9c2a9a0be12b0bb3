"""The stride-frequency task of thesis 5.1 as a Gymnasium environment: one step per gait decision.

An episode is one training trial of ``train_stride`` (a learning task's push, drawn from the
environment's generator): ``reset`` walks to the first touch-down; ``step(action)`` sets omega_h
to the action's value (table 5.2's set, ``Discrete``) and walks to the next touch-down. The
observation is the agent's state (theta_P rad, V_P m/s, f_t N: sensed, never ground truth), the
reward eq 5.1 for the step (``stride_agent.step_reward``), ``fall_reward`` on a fall, which
terminates; the trial's end truncates. The same in-process engine as ``tfs walk``.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from mujoco_bridge.core.robot import RobotSpec, load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.supervisor import apply_params
from tfs_controller.episode import Episode
from tfs_learning.core.stride_agent import StrideAgentConfig, step_reward
from tfs_learning.stride_runner import StrideAgentHook
from tfs_learning.train_stride import AFTER_S, TASKS, V0_MPS, Task, trial_pushes
from tfs_pattern_gen.core.pattern_file import load_pattern

OBS_LOW = np.array([-1.0, -2.0, -60.0], dtype=np.float32)
OBS_HIGH = np.array([1.0, 3.0, 60.0], dtype=np.float32)


class StridePushEnv(gymnasium.Env[np.ndarray, np.int64]):
    metadata = {"render_modes": []}  # noqa: RUF012 (gymnasium.Env declares it so)

    def __init__(self, robot: str | RobotSpec = "nusbip", pattern: str = "x_sym",
                 tasks: tuple[Task, ...] = TASKS, config: StrideAgentConfig | None = None) -> None:
        self.robot = load_robot(robot) if isinstance(robot, str) else robot
        self.pattern = load_pattern(pattern).pattern
        self.tasks = tasks
        self.config = config or StrideAgentConfig.from_yaml()
        self.actions = self.config.actions()
        self.action_space = spaces.Discrete(self.actions.size)
        self.observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        self._episode: Episode | None = None
        self._hook: StrideAgentHook | None = None

    def _obs(self) -> np.ndarray:
        assert self._hook is not None and self._hook.last_observation is not None
        return np.clip(self._hook.last_observation, OBS_LOW, OBS_HIGH).astype(np.float32)

    def _walk_to_touchdown(self) -> bool:
        """Tick until the next touch-down; False when the episode ended first."""
        assert self._episode is not None
        ep = self._episode
        before = ep.ctrl.support.touchdowns
        while ep.ctrl.support.touchdowns == before:
            if not ep.tick():
                return False
        return True

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if self._episode is not None:
            self._episode.close()
        task = self.tasks[int(self.np_random.integers(len(self.tasks)))]
        if options and "task" in options:
            task = next(t for t in self.tasks if t.number == int(options["task"]))
        pushes, t0 = trial_pushes(task, self.np_random, self.pattern.step_period_s)
        self._hook = StrideAgentHook(None, self.robot)
        self._episode = Episode(self.robot, parse_terrain("flat"), self.pattern, V0_MPS,
                                t0 + task.duration_s + AFTER_S, pushes, tick_hook=self._hook)
        self._walk_to_touchdown()
        return self._obs(), {"task": task.number, "push_n": pushes[0].force_n, "push_start_s": t0}

    def step(self, action: np.int64) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        assert self._episode is not None and self._hook is not None, "call reset() first"
        if not self.action_space.contains(action):
            raise ValueError(f"action {action!r} is not in Discrete({self.actions.size})")
        omega = float(self.actions[int(action)])
        ep, hook = self._episode, self._hook
        ep.ctrl.set_pattern(apply_params(ep.ctrl.pattern, {"omega_h_rad_s": omega}))
        walked = self._walk_to_touchdown()
        fell = ep.result.fell
        if fell:
            reward = self.config.fall_reward
        else:
            # The step's record closes at its touch-down (a step cut short by the episode's end: so far).
            step = hook.last_state.step if walked and hook.last_state is not None else hook.sensing.record.summary()
            reward = step_reward(self.config, step, omega, self.pattern.omega_h_rad_s)
        info = {"omega_h_rad_s": omega, "time_s": ep.sim.episode_time_s}
        return self._obs(), float(reward), fell, not walked and not fell, info

    def close(self) -> None:
        if self._episode is not None:
            self._episode.close()
            self._episode = None

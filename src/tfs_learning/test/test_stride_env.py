"""The stride task as a Gymnasium environment."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import tfs_learning.envs  # noqa: F401  (registers tfs/StridePush-v0)
from tfs_learning.envs.stride_push import StridePushEnv
from tfs_learning.train_stride import Task

SHORT = (Task(1, 1.0, (10.0, 12.0), 0.3),)


def test_passes_gymnasiums_env_checker() -> None:
    env = StridePushEnv(tasks=SHORT)
    check_env(env, skip_render_check=True)
    env.close()


def test_one_step_per_gait_decision_and_deterministic_for_a_seed() -> None:
    env = gymnasium.make("tfs/StridePush-v0", tasks=SHORT)
    nominal = int(np.argmin(np.abs(env.unwrapped.actions - 4.36)))  # type: ignore[attr-defined]

    def roll() -> list[tuple[float, float]]:
        obs, info = env.reset(seed=3)
        out = []
        for _ in range(4):
            obs, reward, terminated, _truncated, info = env.step(nominal)
            out.append((float(obs[0]), reward))
            assert info["time_s"] > 0 and not terminated
        return out

    first = roll()
    assert first == roll()
    assert all(r == pytest.approx(2.0) for _, r in first[1:])  # walks the basic pace: k C
    with pytest.raises(ValueError, match="Discrete"):
        env.step(10_000)
    env.close()

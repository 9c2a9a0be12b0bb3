"""The stride agent's training loop: deterministic for a seed, tasks met by streaks."""

from __future__ import annotations

import numpy as np

from mujoco_bridge.core.robot import load_robot
from tfs_learning.core.stride_agent import StrideAgent, StrideAgentConfig
from tfs_learning.train_stride import MET_IN_A_ROW, TASKS, Task, train
from tfs_pattern_gen.core.pattern_file import load_pattern


def test_the_six_tasks_of_5_1_2() -> None:
    assert [t.duration_s for t in TASKS] == [4.0, 3.0, 1.2, 1.5, 1.0, 0.7]
    assert [t.sign for t in TASKS] == [1, 1, 1, -1, -1, -1]
    assert TASKS[2].force_range_n == (50.0, 70.0)


def test_training_is_deterministic_and_an_easy_task_is_met() -> None:
    robot = load_robot("nusbip")
    pattern = load_pattern("x_sym").pattern
    easy = (Task(1, 1.0, (10.0, 12.0), 0.3),)  # a light, short push: walked through from the start

    def once() -> tuple[list[int], np.ndarray]:
        agent = StrideAgent(StrideAgentConfig(layers=16, table_size=1 << 16), robot, pattern.omega_h_rad_s, 0.3)
        run = train(robot, pattern, agent, MET_IN_A_ROW + 1, seed=5, tasks=easy)
        return run.tasks_met, agent.learner.q.weights.copy()

    met_a, w_a = once()
    met_b, w_b = once()
    assert met_a == met_b == [1]
    assert np.array_equal(w_a, w_b)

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


def _agent(robot: object, omega: float) -> StrideAgent:
    return StrideAgent(StrideAgentConfig(layers=16, table_size=1 << 16), robot, omega, 0.3)  # type: ignore[arg-type]


def test_batch_one_is_the_thesis_one_trial_at_a_time_learning() -> None:
    """Trials on copies, their updates replayed, equal learning in the agent itself."""
    from tfs_learning.stride_runner import run_with_agent
    from tfs_learning.train_stride import AFTER_S, V0_MPS, trial_pushes

    robot = load_robot("nusbip")
    pattern = load_pattern("x_sym").pattern
    task = Task(4, -1.0, (30.0, 40.0), 0.6)
    batched = _agent(robot, pattern.omega_h_rad_s)
    run = train(robot, pattern, batched, 2, seed=3, tasks=(task,))
    inline = _agent(robot, pattern.omega_h_rad_s)
    rng = np.random.default_rng(3)
    for _ in range(2):
        pushes, t0 = trial_pushes(task, rng, pattern.step_period_s)
        run_with_agent(robot, pattern, inline, V0_MPS, t0 + task.duration_s + AFTER_S, pushes)
    assert len(run.trials) == 2 and inline.learner.updates == batched.learner.updates > 0
    assert np.array_equal(inline.learner.q.weights, batched.learner.q.weights)


def test_a_batch_learns_the_same_on_worker_processes_as_in_this_one() -> None:
    robot = load_robot("nusbip")
    pattern = load_pattern("x_sym").pattern
    task = Task(4, -1.0, (30.0, 40.0), 0.6)
    weights = []
    for workers in (1, 2):
        agent = _agent(robot, pattern.omega_h_rad_s)
        train(robot, pattern, agent, 2, seed=3, tasks=(task,), batch=2, workers=workers)
        weights.append(agent.learner.q.weights.copy())
    assert np.array_equal(weights[0], weights[1])

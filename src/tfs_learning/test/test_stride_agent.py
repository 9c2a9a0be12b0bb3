"""The stride-frequency agent's core (thesis 5.1.1): reward, momentum estimation, decisions, files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_controller.core.stride_sensing import StepRecord, StepSummary
from tfs_learning.core.stride_agent import (
    StrideAgent,
    StrideAgentConfig,
    effective_mass,
    momentum_delta_omega,
)
from tfs_learning.stride_runner import force_class

ROBOT = load_robot("nusbip")


def _agent(**cfg: object) -> StrideAgent:
    return StrideAgent(StrideAgentConfig(layers=8, table_size=1 << 14, **cfg), ROBOT, 4.36, 0.3)  # type: ignore[arg-type]


def _record(e: float = 0.01, torque: float = 100.0, foot: float = 0.001) -> StepSummary:
    rec = StepRecord()
    for _ in range(10):
        rec.add(e, torque, foot)
    return rec.summary()


def test_action_set_is_table_5_2s() -> None:
    actions = StrideAgentConfig().actions()
    assert actions[0] == pytest.approx(2.9) and actions[-1] == pytest.approx(7.0) and actions.size == 4101


def test_force_classes_of_5_1_1() -> None:
    assert [force_class(f) for f in (0.0, 9.9, 10.0, 29.9, 30.0, 55.0, 90.0, -35.0)] == [
        0.0, 0.0, 20.0, 20.0, 40.0, 60.0, 60.0, -40.0]


def test_reward_is_eq_5_1() -> None:
    agent = _agent()
    c = agent.config
    assert agent.reward(_record(), 4.36) == pytest.approx(c.reward_k * c.reward_c)
    assert agent.reward(_record(), 4.86) == pytest.approx(c.reward_k * (c.reward_c - 0.5))  # |d omega| costs
    failed = _record(e=0.1, torque=450.0)
    assert agent.step_failed(failed)
    assert agent.reward(failed, 4.36) == pytest.approx(-c.reward_k_e_per_m * 0.1 - c.reward_k_tau_per_nm * 50.0)
    assert agent.step_failed(_record(foot=math.radians(1.0)))


def test_momentum_estimation_is_eqs_5_2_to_5_5() -> None:
    m = effective_mass(ROBOT)
    l1, l2 = ROBOT.thigh.length_m, ROBOT.shank.length_m
    assert m == pytest.approx(ROBOT.total_mass_kg() - ROBOT.foot.mass_kg - ROBOT.shank.mass_kg * l1 / (l1 + l2)
                              - ROBOT.thigh.mass_kg * l2 / (l1 + l2))
    assert momentum_delta_omega(20.0, 0.1, 0.3, ROBOT) == pytest.approx(math.pi * (2.0 / m) / 0.3)
    assert momentum_delta_omega(-20.0, 0.1, 0.3, ROBOT) < 0


def test_no_push_and_a_good_step_recover_linearly() -> None:
    agent = _agent(recovery_rad_s_per_step=0.15)
    assert agent.decide(np.array([0.0, 0.4, 0.0]), 5.0, True) == pytest.approx(4.85)
    assert agent.last_source == "recovery"
    assert agent.decide(np.array([0.0, 0.4, 0.0]), 4.40, True) == pytest.approx(4.36)


def test_untried_actions_tie_and_the_nearest_to_the_momentum_estimate_is_tried_first() -> None:
    agent = _agent()
    state = np.array([-0.2, 0.5, 20.0])
    expected = agent.omega_nominal + momentum_delta_omega(20.0, agent.config.momentum_dt_s, 0.3, ROBOT)
    assert agent.decide(state, 4.36, True) == pytest.approx(expected, abs=1e-3)
    assert agent.last_source == "q"


def test_a_fall_is_learned_without_bootstrap() -> None:
    agent = _agent()
    state = np.array([-0.2, 0.5, 20.0])
    omega = agent.decide(state, 4.36, True)
    i = int(np.argmin(np.abs(agent.actions - omega)))
    before = agent.learner.q_values(state)[i]
    delta = agent.learn(_record(), None, fell=True)
    assert delta == pytest.approx(agent.config.fall_reward - before)
    assert agent.learner.q_values(state)[i] < before


def test_policy_files_round_trip_and_bad_files_are_refused(tmp_path: Path) -> None:
    agent = _agent()
    agent.decide(np.array([-0.2, 0.5, 20.0]), 4.36, True)
    agent.learn(_record(), np.array([-0.2, 0.5, 20.0]), fell=False)
    path = tmp_path / "policy.npz"
    agent.save(path, {"command": "test"})
    again = StrideAgent.load(path, ROBOT)
    assert np.array_equal(again.learner.q.weights, agent.learner.q.weights) and not again.learning
    with pytest.raises(ValueError, match="cannot read"):
        StrideAgent.load(tmp_path / "missing.npz", ROBOT)
    (tmp_path / "corrupt.npz").write_bytes(b"not a policy")
    with pytest.raises(ValueError, match="cannot read"):
        StrideAgent.load(tmp_path / "corrupt.npz", ROBOT)
    other = load_robot("nusbip")
    object.__setattr__(other, "name", "hoap1")
    with pytest.raises(ValueError, match="made for robot 'nusbip', not 'hoap1'"):
        StrideAgent.load(path, other)

"""The push stiffness reflex (core.push_stiffness): on while a sensed push lasts and its hold, the
stance knee's kp and kd scaled and nothing else; off, the gains as they were; an unpushed walk the
basic one, tick for tick; bad settings refused with the reason."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from mujoco_bridge.core.pushes import Push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.gains import gains_for_robot
from tfs_controller.core.push_stiffness import SCALED, PushStiffness, PushStiffnessConfig, stiffened
from tfs_controller.episode import run_episode
from tfs_learning.stride_runner import StrideAgentHook, run_with_agent
from tfs_pattern_gen.core.pattern_file import load_pattern

DT = 0.001


def _feed(reflex: PushStiffness, force_n: float, seconds: float) -> list[bool]:
    return [reflex.update(force_n, DT) for _ in range(round(seconds / DT))]


def test_it_switches_on_for_a_sensed_push_and_off_after_the_hold() -> None:
    reflex = PushStiffness(PushStiffnessConfig(filter_s=0.08, threshold_n=8.0, hold_s=0.5))
    assert not any(_feed(reflex, 5.0, 1.0)) and not reflex.active  # below the threshold: no push
    switched = _feed(reflex, -40.0, 0.4)
    assert switched.count(True) == 1 and reflex.active and reflex.activations == 1
    # The filter: 40 N reaches 8 N after about 0.08 ln(40 / 32) = 18 ms.
    assert 0.010 < switched.index(True) * DT < 0.030
    after = _feed(reflex, 0.0, 1.0)
    assert reflex.active is False and after.count(True) == 1
    # Off once the filtered estimate is below 8 N (0.08 ln 5 = 0.13 s) and the 0.5-s hold is over.
    assert 0.60 < after.index(True) * DT < 0.66


@given(scale=st.floats(0.1, 10.0), seconds=st.floats(0.0, 2.0), force=st.floats(-100.0, 100.0))
def test_only_the_stance_knee_is_scaled_and_off_gives_the_gains_back(scale: float, seconds: float,
                                                                     force: float) -> None:
    gains = gains_for_robot(load_robot("nusbip"))
    reflex = PushStiffness(PushStiffnessConfig(stance_knee_scale=scale))
    _feed(reflex, force, seconds)
    applied = reflex.applied(gains)
    for name, value in gains.to_dict().items():
        expected = value * scale if reflex.active and name in SCALED else value
        assert getattr(applied, name) == pytest.approx(expected, rel=1e-12)
    assert stiffened(gains, 1.0) == gains


@pytest.mark.parametrize(("field", "value", "says"), [
    ("stance_knee_scale", 0.0, "stance_knee_scale must be in (0, 10]"),
    ("stance_knee_scale", 11.0, "stance_knee_scale must be in (0, 10]"),
    ("threshold_n", -1.0, "threshold_n must be a finite number >= 0"),
    ("hold_s", float("nan"), "hold_s must be a finite number >= 0"),
    ("filter_s", True, "filter_s must be a finite number >= 0"),
])
def test_bad_settings_are_refused_with_the_reason(field: str, value: object, says: str) -> None:
    with pytest.raises(ValueError, match=says.replace("(", r"\(").replace(")", r"\)").replace("]", r"\]")):
        PushStiffnessConfig(**{field: value})  # type: ignore[arg-type]


def test_a_settings_file_with_an_unknown_key_names_the_file(tmp_path: Path) -> None:
    bad = tmp_path / "push_stiffness.yaml"
    bad.write_text("stance_knee_scale: 1.5\nknee_scale: 2\n")
    with pytest.raises(ValueError, match=f"{bad}: unknown push stiffness settings"):
        PushStiffnessConfig.from_yaml(bad)
    assert PushStiffnessConfig.from_yaml() == PushStiffnessConfig()  # the shipped file: the defaults


def test_an_unpushed_walk_is_the_basic_one_tick_for_tick() -> None:
    robot, pattern = load_robot("nusbip"), load_pattern("x_sym").pattern
    reflex = PushStiffness()
    with_reflex, _ = run_with_agent(robot, pattern, None, 0.8, 6.0, [], stiffness=reflex)
    without, _ = run_with_agent(robot, pattern, None, 0.8, 6.0, [])
    assert reflex.activations == 0
    assert with_reflex.touchdown_times_s == without.touchdown_times_s
    assert with_reflex.distance_m == without.distance_m


def test_a_backward_push_stiffens_the_knee_while_it_lasts() -> None:
    robot, pattern = load_robot("nusbip"), load_pattern("x_sym").pattern
    base = gains_for_robot(robot)
    seen: list[tuple[float, float]] = []
    hook = StrideAgentHook(None, robot, stiffness=PushStiffness())

    def tick(sim, sensed, ctrl) -> None:  # type: ignore[no-untyped-def]
        hook(sim, sensed, ctrl)
        seen.append((sim.episode_time_s, ctrl.gains.stance_knee_kp_nm_rad))

    run_episode(robot, parse_terrain("flat"), pattern, 0.8, 7.5, [Push(5.3, 5.7, -40.0)], tick_hook=tick)
    stiff = [t for t, kp in seen if kp == pytest.approx(1.75 * base.stance_knee_kp_nm_rad)]
    # From within 0.1 s of the push's start to its end (5.7 s), the observer's lag, and the 0.5-s hold.
    assert stiff and 5.3 < stiff[0] < 5.4 and 6.2 < stiff[-1] < 7.0
    assert all(kp == base.stance_knee_kp_nm_rad for t, kp in seen if t < 5.3 or t > 7.0)
    assert hook.stiffness is not None and hook.stiffness.activations >= 1

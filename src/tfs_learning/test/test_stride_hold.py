"""The held-omega search's hook and runs (no ROS)."""

from __future__ import annotations

from mujoco_bridge.core.pushes import Push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import run_episode
from tfs_learning.stride_hold import HeldOmegaHook, hold_search, start_pattern
from tfs_learning.train_stride import TASKS
from tfs_pattern_gen.core.pattern_file import load_pattern

ROBOT = load_robot("nusbip")
PATTERN = load_pattern("x_sym").pattern


def test_held_at_the_pattern_s_own_omega_is_the_unadjusted_walk() -> None:
    pushes = [Push(2.2, 2.9, -55.0)]
    plain = run_episode(ROBOT, parse_terrain("flat"), PATTERN, 0.8, 4.0, pushes)
    hook = HeldOmegaHook(ROBOT, PATTERN.omega_h_rad_s, "touchdown", None, None)
    held = run_episode(ROBOT, parse_terrain("flat"), PATTERN, 0.8, 4.0, pushes, tick_hook=hook)
    assert hook.held_at_s is not None and hook.held_at_s > 2.2
    assert (held.fell, held.fall_time_s, held.touchdowns, held.distance_m) == \
        (plain.fell, plain.fall_time_s, plain.touchdowns, plain.distance_m)


def test_unpushed_nothing_is_held_and_pushed_the_held_omega_stays() -> None:
    quiet = HeldOmegaHook(ROBOT, 6.0, "push", None, None)
    run_episode(ROBOT, parse_terrain("flat"), PATTERN, 0.8, 3.0, tick_hook=quiet)
    assert quiet.held_at_s is None
    seen: list[float] = []

    class Watch(HeldOmegaHook):
        def __call__(self, sim, s, ctrl):  # type: ignore[no-untyped-def]
            super().__call__(sim, s, ctrl)
            seen.append(ctrl.pattern.omega_h_rad_s)

    pushed = Watch(ROBOT, 6.0, "push", None, None)
    run_episode(ROBOT, parse_terrain("flat"), PATTERN, 0.8, 3.0, [Push(1.5, 1.8, 20.0)], tick_hook=pushed)
    assert pushed.held_at_s is not None and 1.5 < pushed.held_at_s < 1.8
    assert set(seen[-100:]) == {6.0} and seen[0] == PATTERN.omega_h_rad_s


def test_the_thesis_start_is_5_1_2_s_classes() -> None:
    assert start_pattern(PATTERN, TASKS[0], "thesis").omega_h_rad_s == 3.5
    assert start_pattern(PATTERN, TASKS[5], "thesis").omega_h_rad_s == 6.3
    assert start_pattern(PATTERN, TASKS[5], "nominal") is PATTERN


def test_a_search_is_deterministic_for_its_seed() -> None:
    runs = [hold_search(ROBOT, PATTERN, (TASKS[5],), (4.36, 5.0), 1, seed=4, workers=1).to_dict() for _ in range(2)]
    assert runs[0] == runs[1] and len(runs[0]["outcomes"]) == 2

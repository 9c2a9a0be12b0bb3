"""Walking controller: sign conventions, reaction-torque structure (eqs 4.3-4.4), support switching."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from tfs_controller.core.gains import COEFFICIENT_NAMES, WalkingGains, derive_gains, gains_for_robot
from tfs_controller.core.support import FOOT_SWITCHES, LEFT, RIGHT, SupportConfig, SupportTracker
from tfs_controller.core.walking import WalkingController, touchdown_phase
from tfs_pattern_gen.core.pattern_file import load_pattern

UPRIGHT = np.array([0.0, 0.0, 0.0, 1.0])


def _quat(pitch: float) -> np.ndarray:
    return np.array([0.0, math.sin(pitch / 2), 0.0, math.cos(pitch / 2)])


@pytest.fixture(scope="module")
def ctrl() -> WalkingController:
    robot = load_robot("nusbip")
    return WalkingController(load_pattern("x_sym").pattern, derive_gains(robot))


def test_trunk_leaning_forward_gives_a_stance_hip_torque_that_pushes_it_back(ctrl: WalkingController) -> None:
    z = np.zeros(6)
    tau = ctrl.reaction_torques(z, z, 0.1, 0.0, z, z, RIGHT)
    # A positive hip torque turns the trunk by -y (backwards): the stance hip carries it.
    assert tau[3] == pytest.approx(0.1 * ctrl.gains.stance_pitch_kp_nm_rad)
    assert np.allclose(tau[[0, 1, 2, 4, 5]], 0.0)
    tau_rate = ctrl.reaction_torques(z, z, 0.0, 0.5, z, z, RIGHT)
    assert tau_rate[3] == pytest.approx(0.5 * ctrl.gains.stance_pitch_kd_nm_s_rad)


def test_stance_hip_subtracts_the_swing_hip_torque(ctrl: WalkingController) -> None:
    z = np.zeros(6)
    q_ref = np.array([-0.3, 0.2, 0.1, 0.0, 0.0, 0.0])  # left is the swing leg
    tau = ctrl.reaction_torques(z, z, 0.05, 0.0, q_ref, z, RIGHT)
    g = ctrl.gains
    assert tau[0] == pytest.approx(g.swing_hip_kp_nm_rad * -0.3)  # eq 4.4
    assert tau[1] == pytest.approx(g.swing_knee_kp_nm_rad * 0.2)
    assert tau[2] == pytest.approx(g.swing_ankle_kp_nm_rad * 0.1)
    # eq 4.3: the net hip torque on the trunk is the pitch term alone.
    assert tau[0] + tau[3] == pytest.approx(g.stance_pitch_kp_nm_rad * 0.05)


def test_stance_knee_drives_hip_angle_and_stance_ankle_drives_knee_angle(ctrl: WalkingController) -> None:
    z = np.zeros(6)
    g = ctrl.gains
    # Stance hip behind its pattern: the knee's reaction must turn the thigh by +y, so tau_knee < 0.
    q_ref = np.zeros(6)
    q_ref[3] = 0.1
    tau = ctrl.reaction_torques(z, z, 0.0, 0.0, q_ref, z, RIGHT)
    assert tau[4] == pytest.approx(-g.stance_knee_kp_nm_rad * 0.1)
    assert tau[5] == 0.0
    # Stance knee below its pattern: the ankle's reaction turns the shank by +y, so tau_ankle < 0.
    q_ref = np.zeros(6)
    q_ref[4] = 0.2
    tau = ctrl.reaction_torques(z, z, 0.0, 0.0, q_ref, z, RIGHT)
    assert tau[5] == pytest.approx(-g.stance_ankle_kp_nm_rad * 0.2)
    assert tau[4] == 0.0
    # Mirror: with the left leg in stance the same law acts on joints 0-2.
    q_ref = np.zeros(6)
    q_ref[0] = 0.1
    tau = ctrl.reaction_torques(z, z, 0.0, 0.0, q_ref, z, LEFT)
    assert tau[1] == pytest.approx(-g.stance_knee_kp_nm_rad * 0.1)


def test_torques_reads_pitch_from_the_imu_quaternion() -> None:
    robot = load_robot("nusbip")
    c = WalkingController(load_pattern("x_sym").pattern, derive_gains(robot))
    q, _ = c.table.sample(c.phase)
    sw = np.zeros(8)
    sw[list(FOOT_SWITCHES[RIGHT])] = 1
    a = c.torques(q, np.zeros(6), _quat(0.2), np.zeros(3), sw, 0.001)
    c2 = WalkingController(load_pattern("x_sym").pattern, derive_gains(robot))
    b = c2.torques(q, np.zeros(6), UPRIGHT, np.zeros(3), sw, 0.001)
    assert a[0] + a[3] - (b[0] + b[3]) == pytest.approx(0.2 * c.gains.stance_pitch_kp_nm_rad, rel=1e-3)


def _feed(tracker: SupportTracker, left: int, right: int, ticks: int) -> list[bool]:
    sw = np.zeros(8)
    sw[list(FOOT_SWITCHES[LEFT])] = left
    sw[list(FOOT_SWITCHES[RIGHT])] = right
    return [tracker.update(sw, 0.001) for _ in range(ticks)]


def test_support_switch_needs_airborne_then_a_debounced_touch() -> None:
    cfg = SupportConfig(touch_ticks=3, airborne_ticks=10, min_swing_s=0.15)
    t = SupportTracker(RIGHT, cfg)
    assert not any(_feed(t, 1, 1, 300))  # double support after touch-down: no switch
    assert not any(_feed(t, 0, 1, 5))  # lifted too briefly
    assert not any(_feed(t, 1, 1, 50))  # ... so this contact is no touch-down
    assert not any(_feed(t, 0, 1, 200))  # swing
    assert not any(_feed(t, 1, 1, 2))  # bounce shorter than the debounce
    assert not any(_feed(t, 0, 1, 20))
    events = _feed(t, 1, 1, 5)
    assert events == [False, False, True, False, False]
    assert t.stance == LEFT and t.touchdowns == 1


def test_support_switch_ignores_a_scuff_right_after_lift_off() -> None:
    t = SupportTracker(RIGHT, SupportConfig(touch_ticks=3, airborne_ticks=10, min_swing_s=0.15))
    _feed(t, 0, 1, 20)  # airborne, but only 20 ms into the swing
    assert not any(_feed(t, 1, 1, 10))
    assert t.stance == RIGHT


def test_phase_resynchronises_at_touch_down_and_waits_for_a_late_foot() -> None:
    robot = load_robot("nusbip")
    pattern = load_pattern("x_sym").pattern
    c = WalkingController(pattern, derive_gains(robot))
    assert c.phase == pytest.approx(touchdown_phase(pattern, RIGHT))
    q, z = np.zeros(6), np.zeros(6)
    right_only = np.zeros(8)
    right_only[list(FOOT_SWITCHES[RIGHT])] = 1
    for _ in range(1500):  # longer than a step: the left foot never lands
        c.torques(q, z, UPRIGHT, np.zeros(3), right_only, 0.001)
    assert c.waiting
    assert c.phase == pytest.approx(touchdown_phase(pattern, LEFT), abs=1e-5)
    both = np.ones(8)
    for _ in range(3):
        c.torques(q, z, UPRIGHT, np.zeros(3), both, 0.001)
    assert c.stance == LEFT and not c.waiting
    assert c.phase == pytest.approx(touchdown_phase(pattern, LEFT))


def test_stance_phase_shift_resynchronises_to_the_planned_touch_down_plus_the_shift() -> None:
    robot = load_robot("nusbip")
    pattern = load_pattern("x_sym").pattern
    c = WalkingController(pattern, derive_gains(robot))
    period = pattern.cycle_period_s
    q, z = np.zeros(6), np.zeros(6)
    right_only = np.zeros(8)
    right_only[list(FOOT_SWITCHES[RIGHT])] = 1
    for _ in range(1500):  # the left foot never lands: the phase waits at its planned touch-down
        c.torques(q, z, UPRIGHT, np.zeros(3), right_only, 0.001)
    assert c.waiting
    c.shift_stance_phase(0.1)
    assert not c.waiting  # released: the stance goes on from the shift
    assert c.phase == pytest.approx((touchdown_phase(pattern, RIGHT) + 0.1 / period) % 1.0)
    # The same arithmetic as the in-process episode had inline (bit for bit: runs stay deterministic).
    for shift in (0.0, 0.2375, -0.05, period):
        c.shift_stance_phase(shift)
        expected = touchdown_phase(c.pattern, c.stance) + shift / period
        expected %= 1.0
        assert c.phase == expected
    c.walk(LEFT)
    c.shift_stance_phase(0.05)
    assert c.phase == pytest.approx((touchdown_phase(pattern, LEFT) + 0.05 / period) % 1.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 10.0, -10.0])
def test_stance_phase_shift_refuses_non_finite_or_longer_than_a_cycle(bad: float) -> None:
    c = WalkingController(load_pattern("x_sym").pattern, derive_gains(load_robot("nusbip")))
    c.waiting = True
    before = c.phase
    with pytest.raises(ValueError, match="phase shift"):
        c.shift_stance_phase(bad)
    assert c.phase == before and c.waiting  # unchanged


def test_standing_mode_uses_the_standing_law() -> None:
    robot = load_robot("nusbip")
    c = WalkingController(load_pattern("x_sym").pattern, derive_gains(robot), mode="stand")
    tau = c.torques(np.zeros(6), np.zeros(6), _quat(0.1), np.zeros(3), np.ones(8), 0.001)
    assert tau[0] == pytest.approx(tau[3]) and tau[0] > 0  # both hips push the trunk back
    c.walk(RIGHT)
    assert c.mode == "walk"


def test_gain_rule_scales_with_the_robot_and_robot_file_gains_override() -> None:
    robot = load_robot("nusbip")
    g = derive_gains(robot)
    assert len(COEFFICIENT_NAMES) == 12
    assert all(v > 0 for v in g.to_dict().values())
    heavy = robot.__class__(**{**robot.__dict__, "trunk": robot.trunk.__class__(
        **{**robot.trunk.__dict__, "mass_kg": 2 * robot.trunk.mass_kg})})
    assert derive_gains(heavy).stance_pitch_kp_nm_rad > g.stance_pitch_kp_nm_rad
    assert derive_gains(heavy).swing_hip_kp_nm_rad == pytest.approx(g.swing_hip_kp_nm_rad)
    own = robot.__class__(**{**robot.__dict__, "gains": {"swing_hip_kp_nm_rad": 123.0}})
    mixed = gains_for_robot(own)
    assert mixed.swing_hip_kp_nm_rad == 123.0
    assert mixed.swing_knee_kp_nm_rad == g.swing_knee_kp_nm_rad
    with pytest.raises(ValueError):
        WalkingGains.from_mapping({"nope": 1.0}, g)


def test_stance_ankle_torque_stays_in_the_foot_budget() -> None:
    """The stance ankle's toe-down torque stays within what the toe transmits (episode.ankle_budget)."""
    import math

    from mujoco_bridge.core.robot import load_robot
    from tfs_controller.episode import ankle_budget, make_controller
    from tfs_pattern_gen.core.pattern_file import load_pattern

    robot = load_robot("nusbip")
    lo, hi = ankle_budget(robot, math.radians(-10))
    w = robot.total_mass_kg() * 9.81 * math.cos(math.radians(10))
    assert lo == -math.inf and 0 < hi < w * robot.foot.toe_length_m
    ctrl = make_controller(robot, load_pattern("x_sym").pattern)
    q = np.zeros(6)
    for knee_err in (-1.0, 1.0):  # large stance-knee errors, both signs
        q_ref = np.zeros(6)
        q_ref[4] = knee_err  # right (stance) knee
        tau = ctrl.reaction_torques(q, np.zeros(6), 0.0, 0.0, q_ref, np.zeros(6), 1)
        blo, bhi = ctrl.ankle_budget_nm
        assert blo - 1e-9 <= tau[5] <= bhi + 1e-9


def test_toe_only_contact_is_no_touchdown_when_refused() -> None:
    """Support request (b): a toe stub early in the swing does not switch the stance."""
    tr = SupportTracker(RIGHT)
    open_ = np.zeros(8)
    for _ in range(300):
        assert not tr.update(open_, 0.001, toe_only_ok=False)
    toe = open_.copy()
    toe[[2, 3]] = 1.0  # left toe switches only
    assert not any(tr.update(toe, 0.001, toe_only_ok=False) for _ in range(20))
    assert tr.stance == RIGHT
    heel = toe.copy()
    heel[[0, 1]] = 1.0
    assert any(tr.update(heel, 0.001, toe_only_ok=False) for _ in range(5))
    assert tr.stance == LEFT
    tr2 = SupportTracker(RIGHT)
    for _ in range(300):
        tr2.update(open_, 0.001)
    assert any(tr2.update(toe, 0.001, toe_only_ok=True) for _ in range(5))


def test_landing_sole_is_read_the_first_tick_the_new_stance_foot_lies_flat() -> None:
    """Slope under the landed foot (thesis 5.3): IMU pitch + the leg's joints, once every switch is closed."""
    from tfs_controller.core.support import HEEL_SWITCHES
    from tfs_controller.core.walking import FLAT_FOOT_WINDOW_S

    c = WalkingController(load_pattern("x_sym").pattern, derive_gains(load_robot("nusbip")))
    z = np.zeros(6)
    right_only = np.zeros(8)
    right_only[list(FOOT_SWITCHES[RIGHT])] = 1
    for _ in range(200):  # left foot airborne
        c.torques(z, z, UPRIGHT, np.zeros(3), right_only, 0.001)
    left_heel = right_only.copy()
    left_heel[list(HEEL_SWITCHES[LEFT])] = 1
    # The left foot lands on its heel on a 10 deg up-slope: the stance moves to it, no reading yet.
    q = np.array([-0.3, 0.0, 0.4, 0.2, 0.0, -0.2])  # left hip + knee + ankle = 0.1 (toe up, sole -0.1)
    pitch = 0.075
    for _ in range(5):
        c.torques(q, z, _quat(pitch), np.zeros(3), left_heel, 0.001)
    assert c.stance == LEFT and c.landing_sole_rad is None
    # Toe down too: the sole lies on the slope; its pitch is -(pitch + hip + knee + ankle).
    for _ in range(3):
        c.torques(q, z, _quat(pitch), np.zeros(3), np.ones(8), 0.001)
    assert c.landing_sole_rad == pytest.approx(-(pitch + 0.1))
    # A later flat reading does not replace the landing one.
    c.torques(q + 0.05, z, _quat(pitch), np.zeros(3), np.ones(8), 0.001)
    assert c.landing_sole_rad == pytest.approx(-(pitch + 0.1))
    # A foot that does not lie flat within the window after its landing gives no reading.
    left_only = np.zeros(8)
    left_only[list(FOOT_SWITCHES[LEFT])] = 1
    for _ in range(200):  # right foot airborne
        c.torques(q, z, _quat(pitch), np.zeros(3), left_only, 0.001)
    right_heel = left_only.copy()
    right_heel[list(HEEL_SWITCHES[RIGHT])] = 1
    for _ in range(round(FLAT_FOOT_WINDOW_S / 0.001) + 20):  # lands on its heel, stays there
        c.torques(q, z, _quat(pitch), np.zeros(3), right_heel, 0.001)
    assert c.stance == RIGHT and c.landing_sole_rad is None
    c.torques(q, z, _quat(pitch), np.zeros(3), np.ones(8), 0.001)  # flat, but too late
    assert c.landing_sole_rad is None


def test_stance_ankle_budget_follows_the_slope_the_pattern_is_played_for() -> None:
    """Slope adaptation changes the sole's slope: the toe-side budget (episode.ankle_budget) follows it."""
    from tfs_controller.episode import ankle_budget, make_controller

    robot = load_robot("nusbip")
    pattern = load_pattern("x_sym").pattern
    c = make_controller(robot, pattern)
    assert c.ankle_budget_nm == ankle_budget(robot, 0.0)
    c.set_pattern(pattern, math.radians(-10.0))
    assert c.ankle_budget_nm == ankle_budget(robot, math.radians(-10.0))
    assert c.ankle_budget_nm is not None and c.ankle_budget_nm[1] < ankle_budget(robot, 0.0)[1]  # type: ignore[index]

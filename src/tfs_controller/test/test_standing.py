"""Standing controller, tick sync and IMU pitch."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.sim import BipedSim
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.imu import pitch_from_quaternion
from tfs_controller.core.standing import StandingController, StandingGains
from tfs_controller.core.tick_sync import TickSync


def test_pitch_from_a_pure_pitch_quaternion() -> None:
    for pitch in (-0.5, 0.0, 0.3):
        assert pitch_from_quaternion(0.0, math.sin(pitch / 2), 0.0, math.cos(pitch / 2)) == pytest.approx(pitch)


def test_tick_sync_releases_a_tick_only_when_complete_and_drops_stale() -> None:
    sync = TickSync(("joints", "imu"))
    assert sync.put("joints", 1, "j1") is None
    assert sync.put("imu", 1, "i1") == {"joints": "j1", "imu": "i1"}
    assert sync.put("imu", 3, "i3") is None
    assert sync.put("joints", 2, "j2") is None  # older than the tick in progress: kept beside it
    assert sync.put("joints", 3, "j3") == {"joints": "j3", "imu": "i3"}
    assert sync.dropped_incomplete == 1  # tick 2, overtaken by tick 3
    assert sync.put("imu", 2, "i2") is None  # older than the last complete tick
    assert sync.dropped_stale == 1


def test_tick_sync_a_stray_stamp_neither_discards_nor_stalls_the_real_ticks() -> None:
    sync = TickSync(("joints", "imu"))
    assert sync.put("joints", 1_000_000, "j") is None
    assert sync.put("imu", 1_000_000, "i") is not None
    assert sync.put("joints", 2_000_000, "j") is None
    assert sync.put("imu", 900_000_000, "stray") is None  # ahead, but within a second: held beside tick 2
    assert sync.put("imu", 2_000_000, "i") == {"joints": "j", "imu": "i"}  # tick 2 not discarded by it
    assert sync.put("imu", 10**18, "future") is None and sync.dropped_future == 1
    assert sync.put("joints", 10**18, "future") is None and sync.dropped_future == 2  # never completes
    assert sync.put("joints", 3_000_000, "j") is None
    assert sync.put("imu", 3_000_000, "i") is not None  # the real ticks go on


def test_gains_scale_with_the_robot_and_refuse_bad_values() -> None:
    small = StandingGains.for_robot(20.0, 0.5)
    big = StandingGains.for_robot(40.0, 0.5)
    assert big.kp_nm_rad[0] == pytest.approx(2 * small.kp_nm_rad[0])
    with pytest.raises(ValueError):
        StandingGains((1.0, 1.0, math.nan), (1.0, 1.0, 1.0), 1.0, 1.0)


def test_the_robot_stands_five_seconds_upright_on_derived_gains() -> None:
    robot = load_robot("nusbip")
    sim = BipedSim(robot, parse_terrain("flat"))
    leg_m = robot.thigh.length_m + robot.shank.length_m
    ctrl = StandingController(StandingGains.for_robot(robot.total_mass_kg(), leg_m))
    for _ in range(5000):
        s = sim.sense()
        x, y, z, w = s.imu_orientation_xyzw
        sim.step(ctrl.torques(s.joint_position_rad, s.joint_velocity_rad_s, pitch_from_quaternion(x, y, z, w),
                              s.imu_angular_velocity_rad_s[1]))
    g = sim.ground_truth()
    assert abs(g.trunk_pitch_rad) < 0.01
    assert not g.non_foot_contact
    assert np.all(sim.sense().contact_normal_force_n > 1.0)

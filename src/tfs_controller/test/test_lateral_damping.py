"""Strategy 2 (thesis 7.1): the damping force generator at the stance ankle (eq 7.3), the sensed
lateral CoM velocity it uses, and hoap1 walking the shipped damping pattern unadjusted."""

from __future__ import annotations

import math
from itertools import pairwise

import mujoco
import numpy as np
import pytest

from mujoco_bridge.core.robot import FEET, load_robot
from mujoco_bridge.core.sim import euler_from_quat_wxyz
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.lateral_damping import CoMModel, ankle_roll_joint_torque
from tfs_controller.core.support import LEFT, RIGHT
from tfs_controller.core.walking3d import WalkingController3D, frontal_index
from tfs_controller.episode import Episode, make_controller, run_episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_pattern_gen.core.frontal import DampingPattern
from tfs_pattern_gen.core.pattern_file import load_pattern

SHIPPED = "hoap1_damping"
# Measured (hoap1, hoap1_damping, 2 s, 4 steps), sensed minus true: the CoM's velocity relative to
# the stance ankle rms 0.0016 m/s, at most 0.012 (the IMU reads half a physics substep late); the
# CoM's own velocity rms 0.026 m/s, at most 0.091 (the stance foot rocks on its edge, and the
# estimate takes its ankle for still); the position within 0.08 mm. Bounds: about twice that.
REL_VELOCITY_RMS_BOUND_M_S = 0.004
REL_VELOCITY_MAX_BOUND_M_S = 0.03
VELOCITY_RMS_BOUND_M_S = 0.06
VELOCITY_MAX_BOUND_M_S = 0.18
POSITION_MAX_BOUND_M = 0.0005


def _shipped() -> tuple[object, object, LateralStart, float]:
    pf = load_pattern(SHIPPED)
    lateral = LateralStart(float(pf.meta.get("start_hip_roll_rad", 0.0)), float(pf.meta["start_roll_rate_rad_s"]))
    return pf, pf.frontal, lateral, float(pf.meta["start_v0_mps"])


def test_the_joint_torque_is_the_reaction_that_pushes_the_com_toward_the_stance_foot() -> None:
    # A positive ankle-roll joint torque turns the leg by -x, which moves the CoM toward +y: toward
    # the left foot. So tau' > 0 (toward the stance foot) is a positive joint torque on the left,
    # a negative one on the right.
    assert ankle_roll_joint_torque(1.0, LEFT) == 1.0 and ankle_roll_joint_torque(1.0, RIGHT) == -1.0
    assert ankle_roll_joint_torque(0.0, RIGHT) == 0.0


def test_the_com_model_puts_the_com_where_mujoco_does() -> None:
    pf, frontal, lateral, v0 = _shipped()
    robot = load_robot("hoap1")
    ep = Episode(robot, parse_terrain("flat"), pf.pattern, v0, 0.2, frontal=frontal, lateral=lateral)  # type: ignore[attr-defined]
    try:
        model = CoMModel.for_robot(robot)
        assert math.isclose(model.mass_kg, robot.total_mass_kg())
        sim = ep.sim
        s = sim.sense()
        u = model.com_from_ankle(list(s.joint_position_rad), RIGHT)
        trunk = sim.model.body("trunk").id
        ankle = sim.data.xanchor[sim.model.joint("right_ankle").id]
        truth = sim.data.subtree_com[trunk] - ankle  # the trunk starts level and unturned: frames agree
        assert np.allclose(u, truth, atol=1e-6)
    finally:
        ep.close()


def test_the_sensed_lateral_velocity_follows_the_ground_truth() -> None:
    pf, frontal, lateral, v0 = _shipped()
    robot = load_robot("hoap1")
    ep = Episode(robot, parse_terrain("flat"), pf.pattern, v0, 2.0, frontal=frontal, lateral=lateral)  # type: ignore[attr-defined]
    sim, dt = ep.sim, ep.dt
    trunk = sim.model.body("trunk").id
    ankles = [sim.model.joint(f"{f}_ankle").id for f in FEET]
    # per tick: stance, sensed y and y_dot, true y and CoM velocity (heading frame, stance sense),
    # the true CoM from the stance ankle (world) and the heading frame's lateral axis
    rows: list[tuple[int, float, float, float, float, np.ndarray, np.ndarray]] = []
    now = mujoco.MjData(sim.model)  # the kinematics of the state itself (sim.data's lag half a substep)
    try:
        while True:
            # the truth of the state the controller is about to read
            now.qpos[:], now.qvel[:] = sim.data.qpos, sim.data.qvel
            mujoco.mj_kinematics(sim.model, now)
            mujoco.mj_comPos(sim.model, now)
            mujoco.mj_comVel(sim.model, now)
            mujoco.mj_subtreeVel(sim.model, now)
            _, _, yaw = euler_from_quat_wxyz(now.qpos[3:7])
            c, sn = math.cos(yaw), math.sin(yaw)
            stance, before = ep.ctrl.stance, ep.ctrl.support.touchdowns
            side = 1.0 if stance == LEFT else -1.0  # toward the stance foot
            r = now.subtree_com[trunk] - now.xanchor[ankles[stance]]
            v = now.subtree_linvel[trunk]
            y_true, v_true = side * (-sn * r[0] + c * r[1]), side * (-sn * v[0] + c * v[1])
            if not ep.tick():
                break
            ctrl = ep.ctrl
            if ctrl.support.touchdowns == before:  # the stance did not switch within the tick
                rows.append((stance, ctrl.lateral_y_m, ctrl.lateral_y_dot_m_s, y_true, v_true, r.copy(),
                             side * np.array([-sn, c, 0.0])))
    finally:
        result = ep.close()
    assert not result.fell and result.touchdowns >= 3
    # against the rate of the CoM's true position relative to the stance ankle: what the
    # kinematics measure (central differences over consecutive ticks of one stance, in the world
    # frame: the heading frame turns with the trunk's yaw)
    e_rel = np.array([0.5 * (a[2] + b[2]) - float(0.5 * (a[6] + b[6]) @ (b[5] - a[5])) / dt
                      for a, b in pairwise(rows) if a[0] == b[0]])
    # against the CoM's own velocity: the stance foot is not quite still (it rocks on its edge)
    e_abs = np.array([row[2] - row[4] for row in rows])
    dy = np.array([row[1] - row[3] for row in rows])
    assert float(np.sqrt(np.mean(e_rel ** 2))) < REL_VELOCITY_RMS_BOUND_M_S
    assert float(np.max(np.abs(e_rel))) < REL_VELOCITY_MAX_BOUND_M_S
    assert float(np.sqrt(np.mean(e_abs ** 2))) < VELOCITY_RMS_BOUND_M_S
    assert float(np.max(np.abs(e_abs))) < VELOCITY_MAX_BOUND_M_S
    assert float(np.max(np.abs(dy))) < POSITION_MAX_BOUND_M


def _controller() -> WalkingController3D:
    robot, pf = load_robot("hoap1"), load_pattern("hoap1_basic")
    ctrl = make_controller(robot, pf.pattern, frontal=pf.frontal)
    assert isinstance(ctrl, WalkingController3D)
    return ctrl


def test_set_frontal_takes_a_damping_pattern_from_the_next_tick() -> None:
    ctrl = _controller()
    assert ctrl.damping is None
    q, qd = np.zeros(12), np.zeros(12)
    quat, gyro, switches = np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(3), np.ones(8)
    ctrl.torques(q, qd, quat, gyro, switches, 0.001)
    assert ctrl.damping_torque_nm == 0.0  # eq 6.5's mode: nothing of strategy 2 computed
    damping = DampingPattern(0.03, 0.0, 20.0)
    ctrl.set_frontal(damping)
    tau = ctrl.torques(q, qd, quat, gyro, switches, 0.001)
    # standing still at t ~ 0: y_dot = 0, so tau' = k_d (R_y w cos(w t) + phi) toward the stance foot
    t, w = ctrl.step_time_s(), ctrl.pattern.omega_h_rad_s
    assert ctrl.lateral_y_dot_m_s == 0.0
    assert math.isclose(ctrl.damping_torque_nm, 20.0 * 0.03 * w * math.cos(w * t))
    ar = frontal_index(ctrl.stance, 2)
    budget = ctrl.ankle_roll_budget_nm
    assert budget is not None
    assert math.isclose(tau[ar], max(-budget, min(budget, ankle_roll_joint_torque(ctrl.damping_torque_nm,
                                                                                   ctrl.stance))))
    # beyond the thesis, eq 7.3's spring: + k_p (y_hat - y), y_hat from the symmetric touch-down
    ctrl.set_frontal(DampingPattern(0.03, 0.0, 20.0, 500.0))
    ctrl.torques(q, qd, quat, gyro, switches, 0.001)
    t = ctrl.step_time_s()
    assert ctrl.com_model is not None
    y_hat = -0.5 * ctrl.com_model.hip_spacing_m + 0.03 * math.sin(w * t)  # phi 0
    assert math.isclose(ctrl.damping_torque_nm, 500.0 * (y_hat - ctrl.lateral_y_m) + 20.0 * 0.03 * w * math.cos(w * t))
    ctrl.set_frontal(damping.with_phi(-0.03 * w))  # a learner's phi: y_dot_hat(0) = 0
    assert ctrl.damping is not None and ctrl.damping.phi_m_s == -0.03 * w
    ctrl.set_frontal(load_pattern("hoap1_basic").frontal)  # type: ignore[arg-type]
    assert ctrl.damping is None  # a FrontalPattern without damping: back to eq 6.5
    with pytest.raises(TypeError):
        ctrl.set_frontal(0.01)  # type: ignore[arg-type]


def test_the_shipped_damping_pattern_walks_unadjusted() -> None:
    # measured: 30 s, 65 steps, no fall (README, 3D walking); here its first 10 s
    pf, frontal, lateral, v0 = _shipped()
    assert frontal.damping is not None  # type: ignore[attr-defined]
    result = run_episode(load_robot("hoap1"), parse_terrain("flat"), pf.pattern, v0, 10.0,  # type: ignore[attr-defined]
                         frontal=frontal, lateral=lateral)  # type: ignore[arg-type]
    assert not result.fell, result.fall_reason
    assert result.touchdowns >= 20


def test_tfs_frontal_damping_writes_a_pattern_that_loads_and_names_its_command(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from mujoco_bridge.cli.main import main

    out = tmp_path / "d.yaml"
    code = main(["frontal", "--strategy", "damping", "--robot", "hoap1", "--pattern", "hoap1_fit", "--v0", "0.3",
                 "--generations", "1", "--check-steps", "2", "--tolerance", "10", "--out", str(out)])
    assert code in (0, 1)  # 1: the end state beyond --tolerance (one generation is no search)
    pf = load_pattern(out)
    assert pf.frontal is not None and pf.frontal.damping is not None and pf.frontal.damping.phi_m_s == 0.0
    assert str(pf.meta["source"]).startswith("tfs frontal --strategy damping --robot hoap1 --pattern hoap1_fit")
    assert 0.2 <= float(pf.meta["start_roll_rate_rad_s"]) <= 3.0

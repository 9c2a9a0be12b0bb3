"""Natural stride frequency of a robot, estimated in simulation (thesis section 4.2).

The thesis: "making all the joints rigid and then push the robot to fall. The
time period that the robot CG bypasses the desired CG magnitude for a step
motion is estimated as the natural step-period". Reading used here:

* the robot stands in its home pose (legs straight, trunk upright) with every
  leg joint locked (MuJoCo joint equality constraints) so it is one rigid body;
* it stands on the support point of the planned motion, the sole point under
  the stance (left) ankle (X = 0 of the pattern), as a pivot (a ``connect``
  equality to the world; ground contacts off), so it falls like the stance
  leg of a step, an inverted pendulum;
* a small forward push, ``push_speed_m_s`` of horizontal CG speed, starts the
  fall from upright (CG over the pivot);
* the natural step period is the time the CG takes to reach the step's CG
  magnitude, half the desired step length ahead of the pivot (a symmetric
  step runs from X- = -L0/2 to X+ = +L0/2 about the stance foot).

``omega_h = pi / T_s``. The falling time depends on the push only
logarithmically (T ~ tau asinh(L0 / (2 v tau)), tau = sqrt(I_p / (m g h)));
the default push is recorded in the result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

DEFAULT_PUSH_M_S = 0.07


@dataclass(frozen=True)
class NaturalFrequency:
    """Estimate and how it was obtained."""

    omega_h_rad_s: float
    natural_step_period_s: float
    push_speed_m_s: float
    cg_target_m: float  # CG distance ahead of the pivot that ends the step (L0 / 2)
    cg_height_m: float  # CG height above the pivot, upright
    pendulum_time_constant_s: float  # tau = sqrt(I_pivot / (m g h)) from the model


def _rigid_pivot_xml(robot, terrain) -> str:
    from mujoco_bridge.core.mjcf import build_mjcf
    from mujoco_bridge.core.robot import JOINT_NAMES

    xml = build_mjcf(robot, terrain, timestep_s=0.001)
    sole = -robot.foot.height_m
    eq = "<equality>" + "".join(
        f'<joint joint1="{name}" solref="0.004 1"/>' for name in JOINT_NAMES
    ) + f'<connect body1="left_foot" anchor="0 0 {sole:.9g}" solref="0.004 1"/></equality>'
    return xml.replace("</mujoco>", eq + "</mujoco>", 1)


def estimate_natural_frequency(
    robot,
    step_length_m: float,
    push_speed_m_s: float = DEFAULT_PUSH_M_S,
    max_time_s: float = 3.0,
) -> NaturalFrequency:
    """Simulate the rigid robot falling from upright about its stance pivot; see the module docstring."""
    from mujoco_bridge.core.terrain import parse_terrain

    if not step_length_m > 0 or not push_speed_m_s > 0:
        raise ValueError("step length and push speed must be > 0")
    model = mujoco.MjModel.from_xml_string(_rigid_pivot_xml(robot, parse_terrain("flat")))
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    trunk = model.body("trunk").id
    pivot = data.xpos[model.body("left_foot").id] - np.array([0.0, 0.0, robot.foot.height_m])
    cg = data.subtree_com[trunk].copy()
    h = float(cg[2] - pivot[2])
    # Rigid rotation about the pivot at rate w (about +y): v = w (dz, -dx) for a point (dx, dz) from it.
    w = push_speed_m_s / h
    hip = data.xpos[trunk] - pivot
    data.qvel[:] = 0.0
    data.qvel[0], data.qvel[1], data.qvel[2] = w * hip[2], -w * hip[0], w
    # Pendulum constant from the model's inertia about the pivot (for the record).
    mass = float(model.body_subtreemass[trunk])
    i_pivot = 0.0
    for b in range(1, model.nbody):
        r = data.xipos[b] - pivot
        i_pivot += model.body_mass[b] * (r[0] ** 2 + r[2] ** 2) + model.body_inertia[b][1]
    tau = math.sqrt(i_pivot / (mass * 9.81 * h))

    target = 0.5 * step_length_m
    x_prev, t_prev = float(cg[0] - pivot[0]), 0.0
    while data.time < max_time_s:
        mujoco.mj_step(model, data)
        x = float(data.subtree_com[trunk][0] - pivot[0])
        if x >= target:
            t = t_prev + (target - x_prev) / (x - x_prev) * (data.time - t_prev)
            return NaturalFrequency(math.pi / t, t, push_speed_m_s, target, h, tau)
        x_prev, t_prev = x, data.time
    raise RuntimeError(f"the CG did not reach {target:.3f} m within {max_time_s} s")

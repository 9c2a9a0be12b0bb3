"""When an episode is over before its duration: a fall, or a diverged simulation.

Both modes use these (the in-process episode and the graph's bridge), so a fall ends a graph run
at the tick it ends an in-process one, and both summaries are computed from the same bag length.
The criteria read ground truth: they end a run, they never feed a controller.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco

if TYPE_CHECKING:  # sim.py imports this module
    from mujoco_bridge.core.sim import BipedSim, FallView, GroundTruth

FALL_HIP_HEIGHT_FRACTION = 0.6  # hip below this fraction of its standing height above the ground
FALL_PITCH_RAD = 0.8
FALL_CHECK_TICKS = 5  # the fall test runs every this many control ticks
# MuJoCo's own instability warnings: it resets the state when it raises them, so the run
# would go on from the reset posture as if nothing had happened.
DIVERGENCE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
                       mujoco.mjtWarning.mjWARN_BADQPOS)


class SimulationDivergedError(RuntimeError):
    """The physics blew up (NaN, infinite or huge accelerations); ``str()`` says when and how."""


def fall_reason(sim: BipedSim, stand_z_m: float, truth: GroundTruth | None = None) -> str | None:
    """Why the robot has fallen (ground truth, ``truth`` when already read this tick), or None."""
    gt: GroundTruth | FallView = sim.fall_view() if truth is None else truth
    x, _, z = gt.trunk_position_m
    if z - sim.terrain.height_at(float(x)) < FALL_HIP_HEIGHT_FRACTION * stand_z_m:
        return "trunk too low"
    if gt.non_foot_contact:
        return "non-foot contact"
    if abs(gt.trunk_pitch_rad) > FALL_PITCH_RAD:
        return "trunk pitch beyond limit"
    if abs(gt.trunk_roll_rad) > FALL_PITCH_RAD:
        return "trunk roll beyond limit"
    return None


class DivergenceWatch:
    """MuJoCo's warning counters of one MjData, read before and after a control tick's steps."""

    def __init__(self, data: mujoco.MjData) -> None:
        # A view of the counters, kept: MjData's memory never moves, and a fresh struct
        # read costs more than the rest of the check (it runs twice a tick).
        self._numbers = data.warning.number

    def counts(self) -> list[int]:
        return self._numbers.tolist()  # type: ignore[no-any-return]

    def check(self, before: list[int], time_s: float) -> None:
        """Raise SimulationDivergedError when a divergence warning was raised since ``before``
        (``counts``). MuJoCo checks positions, velocities and accelerations for NaN and huge
        values itself, and resets the state when it warns: a non-finite state never outlives a step."""
        after = self._numbers.tolist()
        if after == before:  # every tick of a healthy run
            return
        raised = [w.name for w in DIVERGENCE_WARNINGS if after[int(w)] > before[int(w)]]
        if raised:
            raise SimulationDivergedError(f"simulation diverged at {time_s:.3f} s (MuJoCo {', '.join(raised)}: "
                                          "NaN, infinite or huge values; MuJoCo reset the state)")

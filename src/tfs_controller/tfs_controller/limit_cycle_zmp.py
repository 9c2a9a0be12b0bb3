"""Planned ZMP against the ZMP of the limit cycle the controller entrains (thesis 4.3, 4.4).

The thesis: "the center of the actual ZMP location is associated with that of the planned ZMP
location in the basic walking pattern B(t)" (4.3.1), and with low gains "the resulting ZMP
location is shrunk inside the planned ZMP area" (4.4). Both are compared here, per pattern and
across patterns, on one phase grid over the step:

- planned: eq 4.1's ZMP of the planned step (core.planned_motion), from the stance ankle, over
  the single-support step s in [0, Ts] (s = 0 at the swing foot's lift-off = the stance foot's
  touch-down);
- walked: the centre of pressure under the stance foot from the ankle (= ZMP on flat ground;
  mujoco_bridge.analysis, from the recorded foot wrenches), each of the last ``LAST_STEPS``
  steps of a recorded walk resampled from its touch-down to the next, then averaged.

Per pattern: the Pearson correlation of the two curves and their means and ranges. Across
patterns: the correlation of the walked mean against the planned mean.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.core.robot import RobotSpec
from tfs_pattern_gen.core.planned_motion import plan_step
from tfs_pattern_gen.core.tfs import TfsPattern

PHASE = np.linspace(0.0, 1.0, 51)  # fraction of the step
LAST_STEPS = 10  # the steady state: the walk summary's limit-cycle window
Array = NDArray[np.float64]


@dataclass
class ZmpComparison:
    pattern: str
    planned_m: Array  # on PHASE, from the stance ankle
    walked_m: Array
    steps_used: int
    limit_cycle_period_steps: int | None = None  # of the walk (gait_summary): 1, 2 or None (not settled)

    @property
    def r(self) -> float:
        """Pearson correlation of the walked against the planned curve."""
        return float(np.corrcoef(self.planned_m, self.walked_m)[0, 1])

    def to_dict(self) -> dict[str, Any]:
        return {"pattern": self.pattern, "r": self.r, "steps_used": self.steps_used,
                "limit_cycle_period_steps": self.limit_cycle_period_steps,
                "planned_mean_m": float(self.planned_m.mean()), "walked_mean_m": float(self.walked_m.mean()),
                "planned_range_m": float(np.ptp(self.planned_m)), "walked_range_m": float(np.ptp(self.walked_m)),
                "phase": PHASE.tolist(), "planned_m": self.planned_m.tolist(), "walked_m": self.walked_m.tolist()}


def planned_zmp(pattern: TfsPattern, robot: RobotSpec, slope_rad: float = 0.0) -> Array:
    """Eq 4.1's ZMP of the planned step on ``PHASE`` (m from the stance ankle)."""
    plan = plan_step(pattern.chromosome, pattern.omega_h_rad_s, robot, slope_rad)
    step = plan.in_step
    return np.interp(PHASE, plan.s[step] / plan.step_period_s, plan.zmp_x[0][step])


def walked_zmp(bag: Path | str, robot: RobotSpec, last_steps: int = LAST_STEPS) -> tuple[Array, int]:
    """Mean centre of pressure from the stance ankle on ``PHASE`` over the bag's last steps, and
    how many steps it averages. ValueError when the bag holds no complete step with forces."""
    from mujoco_bridge.analysis.events import build_run, centre_of_pressure, gait_events, stance_relative
    from mujoco_bridge.analysis.report import ANALYSIS_TOPICS
    from mujoco_bridge.analysis.series import load_bag

    run = build_run(load_bag(bag, lambda topic, _type: topic in ANALYSIS_TOPICS), robot)
    cop, _ = centre_of_pressure(run)
    curves = []
    for t, rel in stance_relative(run, gait_events(run).steps[-last_steps:], cop):
        ok = np.isfinite(rel)
        if t.size < 2 or ok.sum() < 2:
            continue
        curves.append(np.interp(PHASE, (t[ok] - t[0]) / (t[-1] - t[0]), rel[ok]))
    if not curves:
        raise ValueError(f"{bag}: no complete step with ground reaction forces")
    return np.mean(curves, axis=0), len(curves)


def across_patterns(comparisons: list[ZmpComparison]) -> float | None:
    """Correlation of the walked mean ZMP against the planned mean, across patterns (None: < 3)."""
    if len(comparisons) < 3:
        return None
    planned = [c.planned_m.mean() for c in comparisons]
    walked = [c.walked_m.mean() for c in comparisons]
    return float(np.corrcoef(planned, walked)[0, 1])

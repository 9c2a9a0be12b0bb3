"""The frontal plane of a 3D run: stance per sample and the lateral summary (thesis chapters 6-7).

The thesis judges a 3D walk's lateral behaviour by the CoM's sway (a sinusoid-like
profile, the same from step to step), the lateral velocity (largest at touch-down,
zero about mid-step: figs 6.10-6.11, 7.5-7.6) and the hip roll against its
reference (fig. 6.3). These are the numbers behind those figures, from ground
truth (/ground_truth/com, /ground_truth/odom) and the recorded reference.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.analysis.events import Frontal, Gait, Run, initial_stance
from mujoco_bridge.core.robot import FEET

Array = NDArray[np.float64]


def frontal_of(run: Run) -> Frontal:
    """``run.frontal``, which only a 3D run has."""
    if run.frontal is None:
        raise ValueError("a planar run has no frontal plane")
    return run.frontal


def stance_per_sample(run: Run, gait: Gait) -> NDArray[np.int_]:
    """Index into FEET of the stance foot at every sample: the tracker's, switching at each touch-down."""
    out = np.full(run.t.size, FEET.index(initial_stance(run)), dtype=int)
    for i, foot in gait.touchdowns:
        out[i:] = FEET.index(foot)
    return out


def end_index(run: Run, gait: Gait) -> int:
    """The last sample that counts: the fall's, else the last (as the sagittal summary)."""
    return gait.fall_index if gait.fall_index is not None else run.t.size - 1


def sway_amplitude_m(run: Run, gait: Gait) -> float | None:
    """Half the CoM's lateral peak-to-peak over a gait cycle (two steps), the median over cycles."""
    fr = frontal_of(run)
    spans = [float(np.ptp(fr.com_y[a.i0:b.i1])) for a, b in itertools.pairwise(gait.steps) if b.i1 > a.i0]
    return 0.5 * float(np.median(spans)) if spans else None


def _last_cycle_mean(run: Run, gait: Gait, values: Array) -> float | None:
    """``values``' mean over the last gait cycle (two steps) less its first value: what the sway averages to."""
    if len(gait.steps) < 2:
        return None
    a, b = gait.steps[-2], gait.steps[-1]
    return float(np.mean(values[a.i0:b.i1]) - values[0])


def lateral_drift_m(run: Run, gait: Gait) -> float | None:
    """Where the CoM sways about, over the last gait cycle, from where it started (None under two steps)."""
    return _last_cycle_mean(run, gait, frontal_of(run).com_y)


def heading_change_rad(run: Run, gait: Gait) -> float | None:
    """The trunk's mean heading over the last gait cycle from its start (it yaws to and fro each step)."""
    return _last_cycle_mean(run, gait, np.unwrap(frontal_of(run).yaw).astype(np.float64))  # no 2 pi jumps


def zero_speed_phase(run: Run, gait: Gait) -> float | None:
    """Median step phase (0 at touch-down, 1 at the next) where the CoM's lateral speed first changes sign."""
    fr = frontal_of(run)
    phases = []
    for s in gait.steps:
        v = fr.com_vy[s.i0:s.i1]
        flips = np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1]))
        if flips.size and s.t1 > s.t0:
            phases.append((float(run.t[s.i0 + flips[0] + 1]) - s.t0) / (s.t1 - s.t0))
    return float(np.median(phases)) if phases else None


def hip_roll_rms_error_rad(run: Run, gait: Gait) -> float | None:
    """RMS of both hip rolls against their reference up to the end (None without a reference)."""
    end = end_index(run, gait) + 1
    errors = [run.joints[f"{f}_hip_roll"][:end] - run.reference[f"{f}_hip_roll"][:end]
              for f in FEET if f"{f}_hip_roll" in run.reference]
    if not errors:
        return None
    return float(np.sqrt(np.mean(np.concatenate(errors) ** 2)))


def frontal_summary(run: Run, gait: Gait) -> dict[str, Any]:
    """The summary's frontal fields (3D runs only; a planar summary has none of them)."""
    fr = frontal_of(run)
    end = end_index(run, gait)
    upto = slice(0, end + 1)
    return {
        "model": "3d",
        "lateral_sway_amplitude_m": sway_amplitude_m(run, gait),
        "lateral_drift_m": lateral_drift_m(run, gait),
        "max_lateral_speed_mps": float(np.max(np.abs(fr.com_vy[upto]))),
        "lateral_touchdown_speeds_mps": [float(fr.com_vy[i]) for i, _ in gait.touchdowns],
        "lateral_zero_speed_phase": zero_speed_phase(run, gait),
        "trunk_roll_max_abs_rad": float(np.max(np.abs(fr.roll[upto]))),
        "heading_change_rad": heading_change_rad(run, gait),
        "hip_roll_rms_error_rad": hip_roll_rms_error_rad(run, gait),
    }

"""The thesis's frontal-plane plots of a 3D run (chapters 6-7): PNG files, as ``plots``.

- ``plot_lateral``: lateral CoM position and velocity with the touch-downs and the
  left-support state (figs 6.10-6.11, 7.5-7.6: q_y, qd_y, lstate);
- ``plot_hip_roll``: stance and swing hip roll against the reference, and the trunk
  roll (fig. 6.3's hip roll panel);
- ``plot_frontal_stick``: the legs and trunk projected on the y-z plane, seen from
  the front, at a few instants of the last gait cycle.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.analysis.events import Gait, Run
from mujoco_bridge.analysis.frontal import end_index, frontal_of, stance_per_sample
from mujoco_bridge.analysis.plots import COLORS, STICK_WINDOW_S, _save
from mujoco_bridge.core.robot import FEET

FRONTAL_STICK_INSTANTS = 8  # one gait cycle (two steps) in this many frames
YZ = [1, 2]


def _width_in(run: Run, i0: int, i1: int) -> float:
    """Half an inch per second of run (8-16 in), as the sagittal velocity plot."""
    return min(16.0, max(8.0, 0.5 * float(run.t[i1] - run.t[i0])))


def _range(run: Run, window_s: tuple[float, float] | None) -> tuple[int, int]:
    """Sample range of ``window_s`` (run time from the first sample), else the whole run."""
    if window_s is None:
        return 0, run.t.size - 1
    i0 = int(np.searchsorted(run.t, run.t[0] + window_s[0]))
    i1 = int(np.searchsorted(run.t, run.t[0] + window_s[1], side="right")) - 1
    i0 = min(max(0, i0), run.t.size - 2)
    return i0, max(min(i1, run.t.size - 1), i0 + 1)


def _mark_events(axes: list[plt.Axes], run: Run, gait: Gait, i0: int, i1: int) -> None:
    for ax in axes:
        for i, foot in gait.touchdowns:
            if i0 <= i <= i1:
                ax.axvline(run.t[i], color=COLORS[foot], lw=0.8, alpha=0.8)
        if gait.fall_index is not None and i0 <= gait.fall_index <= i1:
            ax.axvline(run.t[gait.fall_index], color="red", lw=1.5)
        ax.grid(alpha=0.3)


def plot_lateral(run: Run, gait: Gait, path: Path, window_s: tuple[float, float] | None = None) -> Path:
    """Lateral CoM position and velocity, touch-downs (solid, by foot) and the left-support state."""
    fr = frontal_of(run)
    i0, i1 = _range(run, window_s)
    sl = slice(i0, i1 + 1)
    t = run.t[sl]
    fig, (ay, av, al) = plt.subplots(3, 1, figsize=(_width_in(run, i0, i1), 7.0), sharex=True,
                                     gridspec_kw={"height_ratios": [3, 3, 1]})
    ay.plot(t, fr.com_y[sl], color="k", lw=1.0, label="CoM $y$")
    ay.plot(t, fr.trunk_y[sl], color="0.55", lw=0.8, label="hip centre $y$")
    for f in FEET:  # the feet's lines: the CoM sways between them
        ay.plot(t, fr.skel.legs[f].ankle[sl, 1], color=COLORS[f], lw=0.8, ls=":", label=f"{f} ankle $y$")
    ay.set_ylabel("lateral position [m]")
    ay.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    av.plot(t, fr.com_vy[sl], color="k", lw=1.0, label="CoM $v_y$")
    av.plot(t, fr.trunk_vy[sl], color="0.55", lw=0.8, label="trunk $v_y$")
    av.axhline(0.0, color="0.3", lw=0.6)
    av.set_ylabel("lateral velocity [m/s]")
    av.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    left = (stance_per_sample(run, gait) == FEET.index("left")).astype(float)
    al.step(t, left[sl], where="post", color=COLORS["left"], lw=1.0)
    al.set_ylim(-0.2, 1.2)
    al.set_yticks([0, 1])
    al.set_ylabel("left\nsupport")
    al.set_xlabel("time [s]")
    _mark_events([ay, av, al], run, gait, i0, i1)
    ay.set_title("Lateral motion: CoM position and velocity, touch-downs by foot "
                 "(cf. thesis figs 6.10-6.11, 7.5-7.6)", fontsize=10)
    return _save(fig, path)


def _segments(stance: NDArray[np.int_], i0: int, i1: int) -> list[tuple[int, int, int]]:
    """(start, end inclusive, stance foot index) of each run of constant stance in [i0, i1]."""
    cuts = [i0, *(np.flatnonzero(np.diff(stance[i0:i1 + 1])) + i0 + 1).tolist(), i1 + 1]
    return [(a, b, int(stance[a])) for a, b in itertools.pairwise(cuts) if b > a]


def plot_hip_roll(run: Run, gait: Gait, path: Path, window_s: tuple[float, float] | None = None) -> Path:
    """Stance and swing hip roll (solid) against the reference (dashed), coloured by leg; trunk roll."""
    fr = frontal_of(run)
    i0, i1 = _range(run, window_s)
    stance = stance_per_sample(run, gait)
    fig, axes = plt.subplots(3, 1, figsize=(_width_in(run, i0, i1), 7.0), sharex=True)
    for ax, role in zip(axes[:2], ("stance", "swing"), strict=True):
        for a, b, st in _segments(stance, i0, i1):
            foot = FEET[st] if role == "stance" else FEET[1 - st]
            name = f"{foot}_hip_roll"
            span = slice(a, b + 1)
            ax.plot(run.t[span], run.joints[name][span], color=COLORS[foot], lw=1.0)
            if name in run.reference:
                ax.plot(run.t[span], run.reference[name][span], color=COLORS[foot], lw=0.9, ls="--")
        ax.set_ylabel(f"{role} hip roll [rad]")
    for f in FEET:
        axes[0].plot([], [], color=COLORS[f], label=f"{f} leg")
    if run.reference:
        axes[0].plot([], [], color="0.3", ls="--", label="reference")
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    sl = slice(i0, i1 + 1)
    axes[2].plot(run.t[sl], fr.roll[sl], color="k", lw=1.0)
    axes[2].axhline(0.0, color="0.3", lw=0.6, ls="--")  # the body roll's set-point (thesis eq. 6.4)
    axes[2].set_ylabel("trunk roll [rad]")
    axes[2].set_xlabel("time [s]")
    _mark_events(list(axes), run, gait, i0, i1)
    src = f" vs {run.reference_topic}" if run.reference_topic else " (no reference topic recorded)"
    axes[0].set_title(f"Hip roll{src} (cf. thesis fig. 6.3)", fontsize=10)
    return _save(fig, path)


def _stick_instants(run: Run, gait: Gait, window_s: tuple[float, float] | None) -> NDArray[np.int_]:
    """Samples to draw: evenly over ``window_s``, else the last gait cycle before the end, else the start."""
    end = end_index(run, gait)
    if window_s is not None:
        i0, i1 = _range(run, window_s)
    elif len(gait.steps) >= 2:
        i0, i1 = gait.steps[-2].i0, min(gait.steps[-1].i1, end)
    elif gait.steps:
        i0, i1 = gait.steps[-1].i0, min(gait.steps[-1].i1, end)
    else:
        i0, i1 = 0, max(1, min(int(np.searchsorted(run.t, run.t[0] + STICK_WINDOW_S)), end))
    return np.unique(np.linspace(i0, i1, FRONTAL_STICK_INSTANTS).round().astype(int))


def plot_frontal_stick(run: Run, gait: Gait, path: Path, window_s: tuple[float, float] | None = None) -> Path:
    """Legs and trunk on the y-z plane seen from the front (+y, the robot's left, to the right)."""
    fr = frontal_of(run)
    sk = fr.skel
    idx = _stick_instants(run, gait, window_s)
    stance = stance_per_sample(run, gait)
    legs = [sk.legs[f] for f in FEET]
    half_span = 0.6 * max(float(run.robot.hip_spacing_m + run.robot.foot.width_m),
                          float(np.max(np.abs(np.concatenate([leg.ankle[idx, 1] - sk.hip_centre[idx, 1]
                                                              for leg in legs]))))) + 0.03
    z_hi = float(np.max(sk.trunk_top[idx, 2])) + 0.03
    z_lo = min(0.0, float(np.min([np.minimum(leg.sole_inner[idx, 2], leg.sole_outer[idx, 2]) for leg in legs]))) - 0.02
    panel_in = 1.8  # inches per panel's width; its height keeps the axes equal
    size = (panel_in * idx.size, panel_in * (z_hi - z_lo) / (2 * half_span) + 1.0)
    fig, axes = plt.subplots(1, idx.size, figsize=size, sharey=True, squeeze=False)
    com_z = run.com[:, 1]
    for ax, i in zip(axes[0], idx, strict=True):
        centre = float(sk.hip_centre[i, 1])
        ax.plot(*np.array([sk.hip_centre[i], sk.trunk_top[i]])[:, YZ].T, color="0.35", lw=1.5)
        ax.plot(*np.array([sk.legs["left"].hip[i], sk.legs["right"].hip[i]])[:, YZ].T, color="0.35", lw=1.5)
        for f in FEET:
            leg = sk.legs[f]
            sole_mid = 0.5 * (leg.sole_inner[i] + leg.sole_outer[i])
            chain = np.array([leg.hip[i], leg.knee[i], leg.ankle[i], sole_mid])
            ax.plot(*chain[:, YZ].T, color=COLORS[f], lw=1.2)
            ax.plot(*np.array([leg.sole_inner[i], leg.sole_outer[i]])[:, YZ].T, color=COLORS[f], lw=2.5)
        ax.plot([fr.com_y[i]], [com_z[i]], "o", color="k", ms=4)
        ax.plot([fr.com_y[i], fr.com_y[i]], [com_z[i], 0.0], color="k", lw=0.6, ls=":")  # CoM over the ground
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlim(centre - half_span, centre + half_span)
        ax.set_ylim(z_lo, z_hi)
        ax.set_aspect("equal")
        # The heading, since a turned robot's world y-z view is oblique (its sagittal motion leaks in).
        ax.set_title(f"{run.t[i] - run.t[0]:.2f} s, {FEET[stance[i]]} stance\nheading "
                     f"{math.degrees(fr.yaw[i]):+.0f} deg", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.set_xlabel("y [m]", fontsize=8)
    axes[0, 0].set_ylabel("z [m]")
    fig.suptitle("Frontal stick diagram, seen from the front (+y = the robot's left, to the right); "
                 "dot: CoM", fontsize=9)
    return _save(fig, path)

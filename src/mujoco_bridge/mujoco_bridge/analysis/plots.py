"""The thesis's chapter 4 plots from a recorded run (matplotlib, Agg backend, PNG files).

Each ``plot_*`` writes one PNG and returns its path, or returns a string (the
reason) when the run has nothing to show for it (no steps, no forces).
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: no display on CI or the device machines
import matplotlib.pyplot as plt
import numpy as np

from mujoco_bridge.analysis.events import Gait, ReturnMap, Run, centre_of_pressure, stance_relative
from mujoco_bridge.core.robot import FEET

COLORS = {"left": "tab:orange", "right": "tab:blue"}  # as the MJCF's leg materials
DPI = 110
STICK_PERIOD_S = 0.08  # stick diagram sampling: evenly in time, so density shows speed (fig. 4.8)
STICK_ROW_M = 3.0  # metres of walk per row of the stick diagram: the robot ~0.7 m tall stays legible
STICK_MAX_ROWS = 8
STICK_WINDOW_S = 3.0  # the joint plot's span when there are no steps


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _window(run: Run, gait: Gait, n_steps: int, window_s: tuple[float, float] | None = None) -> tuple[int, int]:
    """Sample range of ``window_s`` (run time, from the first sample) if given, else of the last ``n_steps``
    steps (the whole run when ``n_steps`` is 0), or the first seconds when there are none."""
    if window_s is not None:
        t0, t1 = run.t[0] + window_s[0], run.t[0] + window_s[1]
        i0, i1 = int(np.searchsorted(run.t, t0)), int(np.searchsorted(run.t, t1, side="right")) - 1
        return max(0, i0), max(min(i1, run.t.size - 1), max(0, i0) + 1)
    if n_steps == 0:
        return 0, run.t.size - 1
    if gait.steps:
        steps = gait.steps[-n_steps:]
        return steps[0].i0, steps[-1].i1
    end = int(np.searchsorted(run.t, run.t[0] + STICK_WINDOW_S))
    return 0, max(1, min(end, run.t.size - 1))


def plot_velocity(run: Run, gait: Gait, path: Path) -> Path:
    """Forward trunk velocity with touch-down (solid) and X = 0 (dash-dot) instants (fig. 4.7)."""
    # Half an inch per second of run (8-16 in): a step keeps its width however long the run.
    width_in = min(16.0, max(8.0, 0.5 * float(run.t[-1] - run.t[0])))
    fig, ax = plt.subplots(figsize=(width_in, 4.0))
    ax.plot(run.t, run.vx, color="k", lw=1.0, label="trunk $v_x$")
    for i, foot in gait.touchdowns:
        ax.axvline(run.t[i], color=COLORS[foot], lw=0.8, alpha=0.8)
    for s in gait.steps:
        if s.x0_time is not None:
            ax.axvline(s.x0_time, color="0.4", lw=0.8, ls="-.")
    ax.plot([], [], color=COLORS["left"], label="left touch-down")
    ax.plot([], [], color=COLORS["right"], label="right touch-down")
    ax.plot([], [], color="0.4", ls="-.", label="X = 0 (CoM over stance ankle)")
    if gait.fall_index is not None:
        ax.axvline(run.t[gait.fall_index], color="red", lw=1.5, label="fall")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("forward velocity [m/s]")
    ax.set_title("Walking velocity (cf. thesis fig. 4.7)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=5, fontsize=8, frameon=False)  # off the data
    ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_stick(run: Run, gait: Gait, path: Path, window_s: tuple[float, float] | None = None) -> Path:
    """Stick diagram of the sagittal motion, evenly sampled in time (fig. 4.8): the whole run, or ``window_s``.

    The robot keeps one scale (equal axes, STICK_ROW_M of walk per row of the page); a long run is cut
    into rows, one under the other, each labelled with its time span. Past STICK_MAX_ROWS rows the rows
    lengthen instead, and the sticks thin out so each row keeps about the same number."""
    i0, i1 = _window(run, gait, 0, window_s)
    dt = float(np.median(np.diff(run.t)))
    sk = run.skel
    x_all = np.concatenate([sk.hip[i0:i1 + 1, 0], *(sk.legs[f].toe[i0:i1 + 1, 0] for f in FEET),
                            *(sk.legs[f].heel[i0:i1 + 1, 0] for f in FEET)])
    x_lo, x_hi = float(np.min(x_all)) - 0.05, float(np.max(x_all)) + 0.05
    rows = max(1, min(STICK_MAX_ROWS, math.ceil((x_hi - x_lo) / STICK_ROW_M)))
    row_m = (x_hi - x_lo) / rows  # rows of equal length, at most STICK_ROW_M until STICK_MAX_ROWS
    period = STICK_PERIOD_S * max(1.0, row_m / STICK_ROW_M)
    idx = np.arange(i0, i1 + 1, max(1, round(period / dt)))
    z_hi = float(np.max(sk.trunk_top[i0:i1 + 1, 1])) + 0.05
    z_lo = min(0.0, float(np.min([np.minimum(sk.legs[f].heel[i0:i1 + 1, 1], sk.legs[f].toe[i0:i1 + 1, 1])
                                  for f in FEET]))) - 0.05
    width_in = min(12.0, max(6.0, 4.0 * row_m))  # 4 in per metre of walk: a short window is not blown up
    row_in = width_in * (z_hi - z_lo) / row_m + 0.6  # equal axes, plus the row's labels
    fig, axes = plt.subplots(rows, 1, figsize=(width_in, rows * row_in + 0.5), squeeze=False)
    hip_x = sk.hip[:, 0]
    for r, ax in enumerate(axes[:, 0]):
        a, b = x_lo + r * row_m, x_lo + (r + 1) * row_m
        mine = [i for i in idx if a <= hip_x[i] < b or (r == rows - 1 and hip_x[i] >= b)]
        for i in mine:
            ax.plot(*np.array([sk.hip[i], sk.trunk_top[i]]).T, color="0.35", lw=0.8)
            for f in FEET:
                leg = sk.legs[f]
                pts = np.array([sk.hip[i], leg.knee[i], leg.ankle[i], leg.heel[i], leg.toe[i], leg.ankle[i]])
                ax.plot(pts[:, 0], pts[:, 1], color=COLORS[f], lw=0.8, alpha=0.8)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlim(a, b)
        ax.set_ylim(z_lo, z_hi)
        ax.set_aspect("equal")
        ax.set_ylabel("z [m]")
        if mine:
            ax.set_title(f"t {run.t[mine[0]] - run.t[0]:.1f}-{run.t[mine[-1]] - run.t[0]:.1f} s", fontsize=9,
                         loc="left")
    axes[-1, 0].set_xlabel("x [m]")
    span = f"{run.t[i0] - run.t[0]:.1f}-{run.t[i1] - run.t[0]:.1f} s"
    fig.suptitle(f"Stick diagram {span}, one stick per {1000 * period:.0f} ms (cf. thesis fig. 4.8)")
    return _save(fig, path)


def plot_joints(run: Run, gait: Gait, path: Path, window_s: tuple[float, float] | None = None) -> Path:
    """Joint angles (against the reference when recorded) and trunk pitch (fig. 4.9): the last 4 steps,
    or ``window_s``."""
    i0, i1 = _window(run, gait, 4, window_s)
    sl = slice(i0, i1 + 1)
    t = run.t[sl]
    fig, axes = plt.subplots(4, 1, figsize=(10, 8), sharex=True)
    for ax, kind in zip(axes[:3], ("hip", "knee", "ankle"), strict=True):
        for f in FEET:
            name = f"{f}_{kind}"
            ax.plot(t, run.joints[name][sl], color=COLORS[f], lw=1.0, label=f"{f}")
            if name in run.reference:
                ax.plot(t, run.reference[name][sl], color=COLORS[f], lw=0.9, ls="--", label=f"{f} reference")
        ax.set_ylabel(f"{kind} [rad]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))  # beside the curves, not on them
    axes[3].plot(t, run.pitch[sl], color="k", lw=1.0)
    axes[3].set_ylabel("trunk pitch [rad]")
    axes[3].grid(alpha=0.3)
    for ax in axes:
        for i, foot in gait.touchdowns:
            if i0 <= i <= i1:
                ax.axvline(run.t[i], color=COLORS[foot], lw=0.6, ls="-.", alpha=0.7)
    axes[3].set_xlabel("time [s]")
    src = f" vs {run.reference_topic}" if run.reference_topic else " (no reference topic recorded)"
    axes[0].set_title(f"Joint angles{src} (cf. thesis fig. 4.9)")
    return _save(fig, path)


def plot_return_map(rm: ReturnMap, path: Path) -> Path | str:
    """Touch-down speed of step i+1 against step i, with the fixed point and fitted slope."""
    if rm.v.size < 2:
        return f"return map skipped: {rm.v.size} step(s), at least 2 needed"
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    x, y = rm.v[:-1], rm.v[1:]
    ax.plot(x, y, "o-", ms=4, lw=0.5, color="tab:blue", label="steps")
    lo, hi = float(min(x.min(), y.min())), float(max(x.max(), y.max()))
    pad = 0.1 * (hi - lo) + 0.02
    ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], color="0.5", lw=0.8, ls=":", label="$v_{i+1} = v_i$")
    title = "Return map of touch-down speed"
    if rm.fixed_point is not None:
        ax.plot([rm.fixed_point], [rm.fixed_point], "r*", ms=12, label=f"fixed point {rm.fixed_point:.3f} m/s")
        if rm.slope is not None:
            xs = np.array([lo - pad, hi + pad])
            ax.plot(xs, rm.fixed_point + rm.slope * (xs - rm.fixed_point), "r-" if rm.multiplier is not None else "r:",
                    lw=0.8, label=f"fit, slope {rm.slope:.2f} (R$^2$ {rm.r_squared:.2f}, {rm.fit_points} pairs)")
        if rm.multiplier is not None:
            title += f"\nlargest Floquet multiplier ≈ {rm.multiplier:.2f} (R$^2$ {rm.r_squared:.2f})"
        else:
            title += "\nFloquet multiplier withheld: the map does not support a slope"
    ax.set_xlabel("$v_i$ [m/s]")
    ax.set_ylabel("$v_{i+1}$ [m/s]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_zmp(run: Run, gait: Gait, path: Path) -> Path | str:
    """Centre of pressure (= ZMP on flat ground) relative to the stance ankle, with the sole (fig. 4.6b)."""
    if not gait.steps:
        return "ZMP plot skipped: no steps (no touch-downs in the bag)"
    cop, _ = centre_of_pressure(run)
    if not np.isfinite(cop).any():
        return "ZMP plot skipped: no ground reaction forces recorded"
    steps = gait.steps[-4:]
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for s, (t, rel) in zip(steps, stance_relative(run, steps, cop), strict=True):
        ax.plot(t, rel, color=COLORS[s.foot], lw=1.0)
    ft = run.robot.foot
    ax.axhline(ft.toe_length_m, color="k", lw=0.8, ls="--")
    ax.axhline(-ft.heel_length_m, color="k", lw=0.8, ls="--")
    ax.axhline(0.0, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("CoP − stance ankle x [m]")
    ax.set_title(f"ZMP under the stance foot; support polygon [−{ft.heel_length_m:g}, {ft.toe_length_m:g}] m"
                 " (cf. thesis fig. 4.6b)", fontsize=9)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_grf(run: Run, gait: Gait, path: Path) -> Path | str:
    """Ground reaction force vectors over one stance and the required friction |Fx|/Fz (fig. 4.36)."""
    if not gait.steps:
        return "ground reaction force plot skipped: no steps"
    s = gait.steps[-1] if len(gait.steps) < 3 else gait.steps[-2]
    f = run.force[s.foot][s.i0:s.i1]
    if not np.isfinite(f).all():
        return "ground reaction force plot skipped: no foot wrenches recorded"
    cop, _ = centre_of_pressure(run)
    ankle0 = run.skel.legs[s.foot].ankle[s.i0, 0]
    weight = run.robot.total_mass_kg() * 9.81
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6))
    every = max(1, (s.i1 - s.i0) // 25)
    scale = 0.25 / weight  # a body weight draws 0.25 m long
    for k in range(0, s.i1 - s.i0, every):
        x = cop[s.i0 + k] if np.isfinite(cop[s.i0 + k]) else ankle0
        a1.annotate("", xy=(x - ankle0 + scale * f[k, 0], scale * f[k, 2]), xytext=(x - ankle0, 0.0),
                    arrowprops={"arrowstyle": "->", "color": COLORS[s.foot], "lw": 0.8})
    a1.set_xlim(-0.25, 0.35)
    a1.set_ylim(0.0, 0.4)
    a1.set_aspect("equal")
    a1.set_xlabel("x − stance ankle at touch-down [m]")
    a1.set_ylabel(f"force ({scale * 1000:.1f} mm/N)")
    a1.set_title(f"Ground reaction force vectors, {s.foot} stance {s.t0:.2f}-{s.t1:.2f} s (cf. thesis fig. 4.36a)",
                 fontsize=9)
    phase = (run.t[s.i0:s.i1] - s.t0) / max(s.t1 - s.t0, 1e-9)
    fz = f[:, 2]
    mu = np.where(fz > 0.05 * weight, np.abs(f[:, 0]) / np.where(fz > 0, fz, 1.0), np.nan)
    a2.plot(phase, mu, color="k", lw=1.0)
    a2.set_xlabel("stance phase")
    a2.set_ylabel("required friction |Fx|/Fz")
    a2.set_title(f"Required friction coefficient, max {np.nanmax(mu) if np.isfinite(mu).any() else 0:.3f}"
                 " (cf. thesis fig. 4.36b)", fontsize=9)
    a2.grid(alpha=0.3)
    return _save(fig, path)

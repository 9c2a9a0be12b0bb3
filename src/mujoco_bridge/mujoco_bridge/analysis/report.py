"""``analyze``: a bag in, plots + summary JSON + a one-page Markdown report out."""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mujoco_bridge.analysis import frontal_plots, plots
from mujoco_bridge.analysis.bag_robot import resolve_robot
from mujoco_bridge.analysis.events import (
    Gait,
    ReturnMap,
    Run,
    build_run,
    centre_of_pressure,
    gait_events,
    is_reference_topic,
    return_map,
)
from mujoco_bridge.analysis.frontal import frontal_summary
from mujoco_bridge.analysis.series import load_bag
from mujoco_bridge.core.figures import rounded
from mujoco_bridge.core.robot import JOINT_NAMES

ANALYSIS_TOPICS = ("/joint_states", "/foot_contacts", "/ground_truth/odom", "/ground_truth/com",
                   "/left_foot/wrench", "/right_foot/wrench")


def _f(x: float | None, nd: int = 4) -> float | None:
    """JSON-safe rounded float (NaN/inf become null)."""
    if x is None or not math.isfinite(x):
        return None
    return round(float(x), nd)


def gait_summary(run: Run, gait: Gait, rm: ReturnMap) -> dict[str, Any]:
    """The walking summary from recorded topics.

    Field names follow tfs_controller.episode.EpisodeResult (fell, fall_time_s,
    sim_time_s, touchdowns, touchdown_times_s, touchdown_speeds_mps,
    distance_m) so a bag's summary compares field by field with what the
    episode computed while running; the rest is analysis only. The step
    length, period and speed are not here: ``analyze`` takes them from
    tfs_controller.gait_summary, the one definition ``tfs walk`` prints.
    """
    end = gait.fall_index if gait.fall_index is not None else run.t.size - 1
    cop, _ = centre_of_pressure(run)
    ft = run.robot.foot
    outside, mu_max = [], 0.0
    for s in gait.steps:
        rel = cop[s.i0:s.i1] - run.skel.legs[s.foot].ankle[s.i0:s.i1, 0]
        rel = rel[np.isfinite(rel)]
        outside.extend(((rel > ft.toe_length_m) | (rel < -ft.heel_length_m)).tolist())
        f = run.force[s.foot][s.i0:s.i1]
        ok = f[:, 2] > 0.05 * run.robot.total_mass_kg() * 9.81
        if ok.any():
            mu_max = max(mu_max, float(np.max(np.abs(f[ok, 0]) / f[ok, 2])))
    return {
        "fell": gait.fall_index is not None,
        "fall_time_s": _f(float(run.t[gait.fall_index])) if gait.fall_index is not None else None,
        "sim_time_s": _f(float(run.t[-1] - run.t[0])),
        "touchdowns": len(gait.touchdowns),
        "touchdown_times_s": [_f(float(run.t[i])) for i, _ in gait.touchdowns],
        "touchdown_feet": [f for _, f in gait.touchdowns],
        "touchdown_speeds_mps": [_f(float(run.vx[i])) for i, _ in gait.touchdowns],
        "distance_m": _f(float(run.hip[end, 0] - run.hip[0, 0])),
        "steps": len(gait.steps),
        "x0_times_s": [_f(s.x0_time) for s in gait.steps],
        "step_lengths_m": [_f(s.length_m) for s in gait.steps],
        "fixed_point_speed_mps": _f(rm.fixed_point),
        "floquet_multiplier": _f(rm.multiplier),
        "floquet_fit_r2": _f(rm.r_squared),
        "return_map_fit_points": rm.fit_points,
        "floquet_withheld": rm.withheld,
        "zmp_outside_support_share": _f(float(np.mean(outside))) if outside else None,
        "max_required_friction": _f(mu_max) if gait.steps else None,
        "reference_topic": run.reference_topic,
    }


@dataclass
class Analysis:
    """What ``analyze`` produced."""

    summary: dict[str, Any]
    plots: dict[str, Path] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    report: Path | None = None
    timings_s: dict[str, float] = field(default_factory=dict)
    joint_names: tuple[str, ...] = JOINT_NAMES  # the run's robot's


def analyze(bag: Path | str, out_dir: Path | str | None = None, robot: str | None = None,
            reference_topic: str | None = None, make_plots: bool = True,
            window_s: tuple[float, float] | None = None) -> Analysis:
    """Load, find the gait events, summarise; with ``out_dir``, also write the plots and report.md.

    ``robot``: the robot file the run used; None: nusbip for a planar bag, the robot a 3D bag
    names (``analysis.bag_robot``). A 3D run also gets the frontal plots and summary fields.
    ``window_s``: (t0, t1) run time for the stick diagram and joint plot (default: the whole run
    and the last 4 steps), and the frontal plots. Figures are rounded (core.figures), the same
    for JSON and report.

    Raises BagError (one line) for a bag that cannot be read or is no robot run.
    """
    t0 = time.perf_counter()

    def wanted(topic: str, msgtype: str) -> bool:
        return topic in ANALYSIS_TOPICS or topic == reference_topic or is_reference_topic(topic, msgtype)

    bs = load_bag(bag, wanted)
    spec, robot_note = resolve_robot(bs, robot)
    t1 = time.perf_counter()
    run = build_run(bs, spec, reference_topic)
    gait = gait_events(run)
    rm = return_map(gait.steps)
    summary = {"bag": str(bs.path), "robot": spec.name, **gait_summary(run, gait, rm)}
    summary.update(_episode_fields(bag, spec.total_mass_kg()))
    if run.frontal is not None:
        summary.update(frontal_summary(run, gait))
    summary = rounded(summary)
    t2 = time.perf_counter()
    result = Analysis(summary, timings_s={"load": t1 - t0, "events": t2 - t1}, joint_names=spec.joint_names)
    if robot_note:
        result.notes.append(robot_note)
    if not gait.steps:
        result.notes.append("no steps: the run has fewer than two touch-downs (standing, or fell at once)")
    if out_dir is not None and make_plots:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        makers = {
            "velocity": lambda p: plots.plot_velocity(run, gait, p),
            "stick": lambda p: plots.plot_stick(run, gait, p, window_s),
            "joints": lambda p: plots.plot_joints(run, gait, p, window_s),
            "return_map": lambda p: plots.plot_return_map(rm, p),
            "zmp": lambda p: plots.plot_zmp(run, gait, p),
            "grf": lambda p: plots.plot_grf(run, gait, p),
        }
        if run.frontal is not None:
            makers.update({
                "lateral": lambda p: frontal_plots.plot_lateral(run, gait, p, window_s),
                "hip_roll": lambda p: frontal_plots.plot_hip_roll(run, gait, p, window_s),
                "frontal_stick": lambda p: frontal_plots.plot_frontal_stick(run, gait, p, window_s),
            })
        for name, make in makers.items():
            res = make(out / f"{name}.png")
            if isinstance(res, Path):
                result.plots[name] = res
            else:
                result.notes.append(res)
        result.report = write_report(out / "report.md", result)
        result.timings_s["plots"] = time.perf_counter() - t2
    return result


def _episode_fields(bag: Path | str, mass_kg: float) -> dict[str, Any]:
    """The walking issue's summary, by its own code (tfs_controller.gait_summary): the fields
    ``tfs walk`` prints are computed once, the same way, for every bag."""
    try:
        from tfs_controller.gait_summary import summarize_bag
    except ImportError:  # a bridge-only install: the analysis's own fields stand
        return {}
    try:
        return dict(summarize_bag(bag, mass_kg=mass_kg))
    except ValueError:  # not a walking bag (no ticks with contacts, odometry and joints)
        return {}


_CAPTIONS = {
    "velocity": "Forward trunk velocity; touch-downs (solid, by foot) and X = 0 instants (dash-dot).",
    "stick": "Stick diagram of the run (or its --window), evenly sampled in time: dense sticks = slow motion.",
    "joints": "Joint angles (solid) against the pattern reference (dashed) and trunk pitch.",
    "return_map": "Return map of touch-down speed; the slope near the fixed point estimates the largest "
                  "Floquet multiplier (|slope| < 1: the limit cycle is stable), reported when the fit "
                  "has 5 pairs and R^2 >= 0.8.",
    "zmp": "Centre of pressure (ZMP) under the stance foot, relative to the ankle; dashed: the sole.",
    "grf": "Ground reaction force vectors over one stance and the friction coefficient it needs.",
    "lateral": "Lateral CoM position and velocity (ground truth) with the touch-downs by foot and the "
               "left-support state; the thesis's lateral speed is largest at touch-down, zero mid-step.",
    "hip_roll": "Stance and swing hip roll (solid) against the reference (dashed), by leg; the trunk roll.",
    "frontal_stick": "The legs and trunk on the y-z plane, seen from the front, over the last gait cycle "
                     "(or --window); the dot is the CoM.",
}


def floquet_text(s: dict[str, Any]) -> str:
    """The multiplier with its fit quality, or why it is withheld."""
    if s["floquet_multiplier"] is not None:
        return f"{s['floquet_multiplier']} (R^2 {s['floquet_fit_r2']} over {s['return_map_fit_points']} pairs)"
    return f"withheld: {s['floquet_withheld']}" if s["floquet_withheld"] else "none (no steps)"


def write_report(path: Path, a: Analysis) -> Path:
    """One Markdown page: key numbers, notes, then the plots."""
    s = a.summary
    rows = [("bag", f"`{s['bag']}`"), ("robot", s["robot"]), ("simulated time", f"{s['sim_time_s']} s"),
            ("fell", f"{s['fell']}" + (f" at {s['fall_time_s']} s" if s["fell"] else "")),
            ("touch-downs / steps", f"{s['touchdowns']} / {s['steps']}"), ("distance", f"{s['distance_m']} m"),
            ("step length / period (median, last 10 steps)",
             f"{s.get('step_length_m')} m / {s.get('step_period_s')} s"),
            ("mean speed", f"{s.get('mean_speed_mps')} m/s"),
            ("fixed point (touch-down speed)", f"{s['fixed_point_speed_mps']} m/s"),
            ("largest Floquet multiplier (est.)", floquet_text(s)),
            ("ZMP outside the sole (share of stance)", f"{s['zmp_outside_support_share']}"),
            ("max required friction |Fx|/Fz", f"{s['max_required_friction']}"),
            ("reference topic", f"{s['reference_topic']}")]
    if s.get("model") == "3d":
        rows += [("lateral sway amplitude (CoM, median cycle)", f"{s['lateral_sway_amplitude_m']} m"),
                 ("max lateral speed (CoM)", f"{s['max_lateral_speed_mps']} m/s"),
                 ("lateral speed changes sign at (median step phase)", f"{s['lateral_zero_speed_phase']}"),
                 ("lateral drift / heading change", f"{s['lateral_drift_m']} m / {s['heading_change_rad']} rad"),
                 ("max trunk roll", f"{s['trunk_roll_max_abs_rad']} rad"),
                 ("hip roll RMS error (vs reference)", f"{s['hip_roll_rms_error_rad']} rad")]
    lines = [f"# Run report: {Path(s['bag']).name}", "", "| quantity | value |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in rows]
    if a.notes:
        lines += ["", "Notes:", ""] + [f"- {n}" for n in a.notes]
    for name, p in a.plots.items():
        lines += ["", f"![{name}]({p.name})", "", f"*{_CAPTIONS[name]}*"]
    lines += ["", f"Joints: {', '.join(a.joint_names)}. Summary JSON fields as `tfs analyze --json`.", ""]
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


def write_json(path: Path | str, summary: dict[str, Any]) -> None:
    Path(path).write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")

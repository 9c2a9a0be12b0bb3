"""Gait summary of a walking run, computed from its recorded bag.

Pure functions over arrays (reusable by the analysis tool) plus one loader,
``load_gait_arrays``, that reads them from a bag. Computing the summary from
the bag rather than from the live run proves the bag holds the run.

Touch-downs are found by replaying the recorded /foot_contacts switches
through the controller's own debounced tracker (core.support), starting with
the right foot in stance as episodes do, so the summary and the controller
count the same steps. Speeds are the trunk's (/ground_truth/odom).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tfs_controller.core.support import RIGHT, SupportConfig, SupportTracker

G = 9.81
LAST_STEPS = 10  # steps used for the steady-state medians and the limit cycle test
CYCLE_TOLERANCE = 0.03  # touch-down speeds within 3 % of their mean = converged
LATERAL_STEPS = 50  # 3D: the touch-downs whose lateral speed tells a periodic lateral motion (#14)


def lateral_speed_spread(vy_at_touchdowns: ArrayLike, legs: ArrayLike, last: int = LATERAL_STEPS) -> float | None:
    """3D: how periodic the lateral motion is. Over the last ``last`` touch-downs, each landing
    leg's lateral speeds against their own mean (left and right landings need not mirror: a
    two-step cycle is periodic too); the largest deviation as a fraction of that mean's size.
    None below ``last`` touch-downs."""
    v = np.asarray(vy_at_touchdowns, dtype=float)[-last:]
    leg = np.asarray(legs)[-last:]
    if v.size < last:
        return None
    worst = 0.0
    for side in np.unique(leg):
        vs = v[leg == side]
        mean = abs(float(np.mean(vs)))
        if not mean > 0.0:
            return None
        worst = max(worst, float(np.max(np.abs(vs - np.mean(vs)))) / mean)
    return worst


@dataclass
class GaitArrays:
    """Per-tick arrays of one run (all on the same tick grid)."""

    t_s: NDArray[np.float64]  # (N,) from the first tick
    switches: NDArray[np.float64]  # (N, 8) contact switches 0/1, CONTACT_POINTS order
    trunk_x_m: NDArray[np.float64]
    trunk_z_m: NDArray[np.float64]
    trunk_vx_mps: NDArray[np.float64]
    trunk_pitch_rad: NDArray[np.float64]
    joint_velocity: NDArray[np.float64]  # (N, joints)
    joint_effort: NDArray[np.float64]  # (N, joints) applied torques
    trunk_roll_rad: NDArray[np.float64] | None = None  # 3D robots (None: planar, no roll)
    # 3D robots: lateral velocity in the heading frame (world y turned by the trunk's yaw, so a
    # turning walk's forward speed does not read as sway)
    trunk_vy_mps: NDArray[np.float64] | None = None


def roll_pitch(quat_xyzw: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Trunk roll and pitch (ZYX) of (N, 4) quaternions. A planar trunk's (x = z = 0) pitch is
    ``2 atan2(y, w)``, exact beyond +-90 degrees too, as planar summaries have always read it."""
    q = np.asarray(quat_xyzw, dtype=float).reshape(-1, 4)
    x, y, z, w = q.T
    planar = (x == 0.0) & (z == 0.0)
    roll = np.where(planar, 0.0, np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y)))
    euler_pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    return roll, np.where(planar, 2.0 * np.arctan2(y, w), euler_pitch)


def touchdowns(t_s: ArrayLike, switches: ArrayLike, stance: int = RIGHT,
               config: SupportConfig | None = None) -> tuple[NDArray[np.int_], NDArray[np.int_]]:
    """Tick indices of the touch-downs and the leg that landed, by the controller's debounce."""
    t = np.asarray(t_s, dtype=float)
    sw = np.asarray(switches, dtype=float)
    tracker = SupportTracker(stance, config)
    idx, legs = [], []
    dts = np.diff(t, prepend=t[0] - (t[1] - t[0] if t.size > 1 else 0.001))
    for i in range(t.size):
        if tracker.update(sw[i], float(dts[i])):
            idx.append(i)
            legs.append(tracker.stance)
    return np.array(idx, dtype=int), np.array(legs, dtype=int)


def limit_cycle_period(speeds: ArrayLike, last: int = LAST_STEPS, tol: float = CYCLE_TOLERANCE) -> int | None:
    """1 if the last ``last`` touch-down speeds are within ``tol`` of their mean, 2 if odd
    and even steps each are (a two-step cycle), else None (not converged or too few steps)."""
    v = np.asarray(speeds, dtype=float)[-last:]
    if v.size < last:
        return None

    def tight(x: NDArray[np.float64]) -> bool:
        m = float(np.mean(x))
        return m > 0.0 and bool(np.all(np.abs(x - m) <= tol * m))

    if tight(v):
        return 1
    if tight(v[0::2]) and tight(v[1::2]):
        return 2
    return None


def velocity_min_phase(vx: ArrayLike, td_idx: ArrayLike, last: int = LAST_STEPS) -> float | None:
    """Median over the last steps of the fraction of the step at which forward speed is lowest."""
    v = np.asarray(vx, dtype=float)
    td = np.asarray(td_idx, dtype=int)
    fractions = []
    for a, b in itertools.pairwise(td):
        if b - a >= 2:
            fractions.append(float(np.argmin(v[a:b])) / (b - a))
    return float(np.median(fractions[-last:])) if fractions else None


def cost_of_transport(effort: ArrayLike, joint_velocity: ArrayLike, dt_s: ArrayLike,
                      mass_kg: float, distance_m: float) -> float | None:
    """Mechanical cost of transport: sum |tau qdot| dt / (m g d)."""
    if distance_m <= 0.0 or mass_kg <= 0.0:
        return None
    power = np.abs(np.asarray(effort) * np.asarray(joint_velocity)).sum(axis=1)
    return float(np.sum(power * np.asarray(dt_s)) / (mass_kg * G * distance_m))


def heading_lateral_velocity(quat_xyzw: ArrayLike, vx: ArrayLike, vy: ArrayLike) -> NDArray[np.float64]:
    """World (vx, vy) of (N,) samples in the heading frame's lateral axis (yaw of (N, 4) quaternions)."""
    q = np.asarray(quat_xyzw, dtype=float)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return -np.sin(yaw) * np.asarray(vx, dtype=float) + np.cos(yaw) * np.asarray(vy, dtype=float)


def summarize_arrays(a: GaitArrays, *, mass_kg: float, duration_s: float | None = None,
                     fall_height_m: float | None = None, fall_pitch_rad: float = 0.8) -> dict[str, Any]:
    """The gait summary (see the module docstring) of recorded arrays."""
    n = a.t_s.size
    dt = float(np.median(np.diff(a.t_s))) if n > 1 else 0.001
    sim_time = float(a.t_s[-1] - a.t_s[0] + dt) if n else 0.0
    td, legs = touchdowns(a.t_s, a.switches)
    fall_time = None
    bad = np.abs(a.trunk_pitch_rad) > fall_pitch_rad
    if a.trunk_roll_rad is not None:  # 3D: the episode's roll limit is its pitch limit (core.episode_end)
        bad |= np.abs(a.trunk_roll_rad) > fall_pitch_rad
    if fall_height_m is not None:
        bad |= a.trunk_z_m < fall_height_m
    if np.any(bad):
        fall_time = float(a.t_s[int(np.argmax(bad))] - a.t_s[0])
    elif duration_s is not None and sim_time < duration_s - 2 * dt:
        fall_time = sim_time  # the episode stopped early: its fall detector fired
    distance = float(a.trunk_x_m[-1] - a.trunk_x_m[0]) if n else 0.0
    speeds = a.trunk_vx_mps[td].tolist()
    td_t = a.t_s[td]
    td_x = a.trunk_x_m[td]
    lengths = np.diff(td_x)[-LAST_STEPS:]
    periods = np.diff(td_t)[-LAST_STEPS:]
    cycle = limit_cycle_period(speeds)
    return {
        "fell": fall_time is not None,
        "fall_time_s": fall_time,
        "steps": int(td.size),
        "sim_time_s": sim_time,
        "distance_m": distance,
        "mean_speed_mps": distance / sim_time if sim_time > 0 else 0.0,
        "step_length_m": float(np.median(lengths)) if lengths.size else None,
        "step_period_s": float(np.median(periods)) if periods.size else None,
        "touchdown_times_s": (td_t - a.t_s[0]).tolist() if n else [],
        "touchdown_speeds_mps": speeds,
        "limit_cycle_period_steps": cycle,
        "trunk_pitch_max_abs_rad": float(np.max(np.abs(a.trunk_pitch_rad))) if n else 0.0,
        "velocity_min_phase": velocity_min_phase(a.trunk_vx_mps, td),
        "cost_of_transport": cost_of_transport(a.joint_effort, a.joint_velocity, np.full(n, dt), mass_kg, distance),
        **({} if a.trunk_roll_rad is None else
           {"trunk_roll_max_abs_rad": float(np.max(np.abs(a.trunk_roll_rad))) if n else 0.0}),
        **({} if a.trunk_vy_mps is None else
           {"touchdown_lateral_speeds_mps": a.trunk_vy_mps[td].tolist(),
            "touchdown_lateral_speed_spread": lateral_speed_spread(a.trunk_vy_mps[td], legs)}),
    }


class GaitLog:
    """The arrays ``load_gait_arrays`` reads from a bag, taken from a live episode instead
    (``Episode(tick_hook=log.on_tick)``): the same per-tick values the recorder would write
    (/foot_contacts switches, /ground_truth/odom, /joint_states), so the summary is the same,
    without the cost of serialising and writing a bag (searches and ``tfs fit`` walk hundreds)."""

    def __init__(self, contact_threshold_n: float) -> None:
        self.contact_threshold_n = contact_threshold_n
        self._rows: list[tuple[Any, ...]] = []
        self._is_3d = False

    def on_tick(self, sim: Any, sensed: Any, _controller: Any) -> None:
        """Episode tick hook: the tick's state, before it is stepped (as the bag stamps it)."""
        g = sim.ground_truth()
        self._is_3d = bool(sim.robot.is_3d)
        self._rows.append((sim.clock_ns, sensed.contact_normal_force_n > self.contact_threshold_n,
                           float(g.trunk_position_m[0]), float(g.trunk_position_m[2]),
                           float(g.trunk_linear_velocity_m_s[0]), float(g.trunk_linear_velocity_m_s[1]),
                           g.trunk_quat_wxyz[[1, 2, 3, 0]],  # the odom quaternion, read as the bag's is
                           sensed.joint_velocity_rad_s.copy(), sensed.joint_effort_nm.copy()))

    def arrays(self) -> GaitArrays:
        if not self._rows:
            raise ValueError("no tick was logged")
        ns, sw, x, z, vx, vy, quat, qd, tau = zip(*self._rows, strict=True)
        stamps = np.asarray(ns, dtype=np.int64)
        roll, pitch = roll_pitch(np.asarray(quat))
        return GaitArrays(t_s=(stamps - stamps[0]) * 1e-9, switches=np.asarray(sw, dtype=float),
                          trunk_x_m=np.asarray(x), trunk_z_m=np.asarray(z), trunk_vx_mps=np.asarray(vx),
                          trunk_pitch_rad=pitch, joint_velocity=np.asarray(qd),
                          joint_effort=np.asarray(tau), trunk_roll_rad=roll if self._is_3d else None,
                          trunk_vy_mps=heading_lateral_velocity(quat, vx, vy) if self._is_3d else None)


def load_gait_arrays(bag: Path | str) -> GaitArrays:
    """Read the arrays from a walking bag (/foot_contacts, /ground_truth/odom, /joint_states).

    Through the analysis tool's array loader (mujoco_bridge.analysis.series), so
    ``tfs analyze`` and ``tfs walk`` read a bag the same way, matched by header stamp.
    """
    from mujoco_bridge.analysis.series import load_bag

    topics = ("/foot_contacts", "/ground_truth/odom", "/joint_states")
    bs = load_bag(bag, topics)
    contacts, odom, joints = (bs.require(t) for t in topics)
    stamps = np.intersect1d(np.intersect1d(np.round(contacts.t * 1e9).astype(np.int64),
                                           np.round(odom.t * 1e9).astype(np.int64)),
                            np.round(joints.t * 1e9).astype(np.int64))
    if stamps.size == 0:
        raise ValueError(f"{bag}: no tick has contacts, odometry and joint states together")

    def rows(ts: Any) -> NDArray[np.int_]:
        ns = np.round(ts.t * 1e9).astype(np.int64)
        _, first = np.unique(ns, return_index=True)  # a re-sent state (late command) counts once
        return first[np.searchsorted(ns[first], stamps)]

    c, o, j = rows(contacts), rows(odom), rows(joints)
    roll, pitch = roll_pitch(odom["orientation"][o])
    is_3d = joints["position"].shape[1] > 6
    return GaitArrays(
        t_s=(stamps - stamps[0]) * 1e-9,
        switches=contacts["position"][c],
        trunk_x_m=odom["position"][o, 0], trunk_z_m=odom["position"][o, 2], trunk_vx_mps=odom["linear"][o, 0],
        trunk_pitch_rad=pitch,
        joint_velocity=joints["velocity"][j], joint_effort=joints["effort"][j],
        trunk_roll_rad=roll if is_3d else None,
        trunk_vy_mps=(heading_lateral_velocity(odom["orientation"][o], odom["linear"][o, 0], odom["linear"][o, 1])
                      if is_3d else None),
    )


def summarize_bag(bag: Path | str, *, mass_kg: float, duration_s: float | None = None,
                  fall_height_m: float | None = None) -> dict[str, Any]:
    """Gait summary plus ``bag`` and message counts per topic, all from the bag."""
    from mujoco_bridge.bag.reader import bag_info

    out = summarize_arrays(load_gait_arrays(bag), mass_kg=mass_kg, duration_s=duration_s,
                           fall_height_m=fall_height_m)
    info = bag_info(bag)
    out["bag"] = str(bag)
    out["message_counts"] = {t["name"]: t["count"] for t in info["topics"]}
    return out

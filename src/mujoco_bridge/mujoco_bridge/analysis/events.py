"""Gait events from recorded topics: touch-downs, steps, X = 0 instants, the return map.

Everything is computed from what the bag holds: foot contact switches
(/foot_contacts), joint angles and trunk pose (for the ankle positions), the
whole-body CoM and the trunk velocity (ground truth). A 3D robot's run is the
same sagittal run (its points projected on x-z) plus ``Run.frontal``: the
lateral CoM, the trunk's lateral velocity, roll and yaw, and the 3D points.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import cast

import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.analysis.kinematics import Skeleton, skeleton, trunk_pitch
from mujoco_bridge.analysis.kinematics3d import Skeleton3D, euler_zyx, sagittal, skeleton_3d
from mujoco_bridge.analysis.series import BagSeries, TopicSeries
from mujoco_bridge.bag.reader import BagError
from mujoco_bridge.core.episode_end import FALL_HIP_HEIGHT_FRACTION, FALL_PITCH_RAD
from mujoco_bridge.core.mjcf import standing_hip_height
from mujoco_bridge.core.robot import CONTACT_POINTS, FEET, FRONTAL_JOINT_NAMES, RobotSpec

Array = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

MIN_SWING_S = 0.05  # a foot must be off this long before a new contact counts as a touch-down (chatter)
MIN_FZ_N = 5.0  # below this the centre of pressure is undefined


@dataclass
class Frontal:
    """What a 3D run adds, on the run's time base: the frontal plane (and the heading)."""

    com_y: Array  # whole-body CoM, world y (lateral, + = left)
    com_vy: Array  # its rate (the CoM topic differentiated on its own stamps)
    trunk_y: Array  # the hip centre's world y
    trunk_vy: Array  # the trunk's lateral velocity (odometry)
    roll: Array  # trunk roll (intrinsic z-y-x), + = a turn about +x: the left side up
    yaw: Array  # trunk heading
    skel: Skeleton3D


@dataclass
class Run:
    """A bag's topics resampled onto the /joint_states time base (all arrays length N)."""

    robot: RobotSpec
    t: Array
    joints: dict[str, Array]
    hip: Array  # (N, 2) world x, z of the hip axis
    pitch: Array
    vx: Array  # forward trunk velocity
    com: Array  # (N, 2)
    contact: dict[str, BoolArray]  # foot -> bool (any of its 4 switches)
    contact_switches: BoolArray  # (N, 8) bool, CONTACT_POINTS order
    point_force: Array  # (N, 8) normal force per contact point
    force: dict[str, Array]  # foot -> (N, 3) world ground reaction force
    torque: dict[str, Array]  # foot -> (N, 3) about the ankle
    skel: Skeleton
    reference: dict[str, Array] = field(default_factory=dict)  # joint -> reference angle, when recorded
    reference_topic: str | None = None
    frontal: Frontal | None = None  # 3D robots only


def _on(t: Array, ts: TopicSeries, values: Array) -> Array:
    """``values`` (sampled at ts.t) on the time base ``t``; exact copy when the stamps agree."""
    if ts.t.size == t.size and np.array_equal(ts.t, t):
        return values
    if values.ndim == 1:
        return np.interp(t, ts.t, values)
    return np.stack([np.interp(t, ts.t, values[:, k]) for k in range(values.shape[1])], axis=1)


def _unique_times(ts: TopicSeries) -> TopicSeries:
    """Drop repeated stamps (a replay recorded twice, a reset) so interpolation stays defined."""
    keep = np.concatenate([[True], np.diff(ts.t) > 0])
    if keep.all():
        return ts
    return TopicSeries(ts.topic, ts.msgtype, ts.t[keep], {k: v[keep] for k, v in ts.fields.items()}, ts.names)


def is_reference_topic(topic: str, msgtype: str) -> bool:
    """A JointState topic from the pattern generator (its name mentions reference or pattern)."""
    return msgtype == "sensor_msgs/msg/JointState" and ("reference" in topic or "pattern" in topic)


def find_reference_topic(bs: BagSeries) -> str | None:
    """The first reference topic in the bag, if any."""
    return next((n for n, typ in sorted(bs.types.items()) if is_reference_topic(n, typ)), None)


def is_3d_joint_names(names: list[str]) -> bool:
    """Whether a /joint_states name list is a 3D robot's (it has the frontal joints)."""
    return all(n in names for n in FRONTAL_JOINT_NAMES)


def build_run(bs: BagSeries, robot: RobotSpec, reference_topic: str | None = None) -> Run:
    """Align the topics the analysis needs; BagError names the first one missing."""
    js = _unique_times(bs.require("/joint_states"))
    if len(js) < 2:
        raise BagError(bs.path, "fewer than 2 /joint_states messages: nothing to analyse")
    t = js.t
    if not robot.is_3d and is_3d_joint_names(js.names):
        raise BagError(bs.path, f"a 3D run ({len(js.names)} joints in /joint_states) but robot {robot.name} is "
                       "planar: pass --robot with the 3D robot the run used")
    missing = [n for n in robot.joint_names if n not in js.names]
    if missing:
        raise BagError(bs.path, f"/joint_states lacks joints {missing}")
    joints = {n: js.column("position", n) for n in robot.joint_names}
    odom = _unique_times(bs.require("/ground_truth/odom"))
    hip = _on(t, odom, odom["position"][:, [0, 2]])
    frontal = None
    if robot.is_3d:
        position = _on(t, odom, odom["position"])
        quat_wxyz = _on(t, odom, odom["orientation"][:, [3, 0, 1, 2]])
        roll, pitch, yaw = euler_zyx(quat_wxyz)
        sk3 = skeleton_3d(robot, position, quat_wxyz, joints)
    else:
        pitch = _on(t, odom, trunk_pitch(odom["orientation"]))
    vx = _on(t, odom, odom["linear"][:, 0])
    com_ts = bs.get("/ground_truth/com")
    com_ts = None if com_ts is None else _unique_times(com_ts)
    com = _on(t, com_ts, com_ts["point"][:, [0, 2]]) if com_ts is not None else hip.copy()
    if robot.is_3d:
        trunk_vy = _on(t, odom, odom["linear"][:, 1])
        if com_ts is not None and len(com_ts) > 1:
            com_y = _on(t, com_ts, com_ts["point"][:, 1])
            com_vy = _on(t, com_ts, np.gradient(com_ts["point"][:, 1], com_ts.t))
        else:  # no CoM recorded: the trunk stands in, as for the sagittal CoM
            com_y, com_vy = position[:, 1].copy(), trunk_vy.copy()
        frontal = Frontal(com_y, com_vy, position[:, 1], trunk_vy, roll, yaw, sk3)
    fc = _unique_times(bs.require("/foot_contacts"))
    switches = _on(t, fc, fc["position"]) > 0.5
    forces = _on(t, fc, fc["effort"])
    idx = {n: i for i, n in enumerate(fc.names)}
    contact = {f: cast(BoolArray, switches[:, [idx[p] for p in CONTACT_POINTS if p.startswith(f + "_")]].any(axis=1))
               for f in FEET}
    point_force = np.stack([forces[:, idx[p]] for p in CONTACT_POINTS], axis=1)
    force, torque = {}, {}
    for f in FEET:
        w = bs.get(f"/{f}_foot/wrench")
        if w is None:
            force[f] = torque[f] = np.full((t.size, 3), np.nan)
        else:
            w = _unique_times(w)
            force[f], torque[f] = _on(t, w, w["force"]), _on(t, w, w["torque"])
    ordered = np.stack([switches[:, idx[p]] for p in CONTACT_POINTS], axis=1)
    skel = sagittal(sk3) if robot.is_3d else skeleton(robot, hip, pitch, joints)
    run = Run(robot, t, joints, hip, pitch, vx, com, contact, ordered, point_force, force, torque, skel,
              frontal=frontal)
    ref_name = reference_topic or find_reference_topic(bs)
    ref = bs.get(ref_name) if ref_name else None
    if ref is not None and ref["position"].shape[1]:
        ref = _unique_times(ref)
        run.reference = {n: _on(t, ref, ref.column("position", n)) for n in robot.joint_names if n in ref.names}
        run.reference_topic = ref_name
    return run


@dataclass
class Step:
    """One step: from the touch-down of ``foot`` (its stance begins) to the next touch-down."""

    foot: str
    i0: int  # sample index of the touch-down
    i1: int  # sample index of the next touch-down (exclusive end)
    t0: float
    t1: float
    v_touchdown: float  # forward trunk velocity at the touch-down
    length_m: float  # the next touch-down foot's ankle ahead of this stance ankle, at t1
    x0_time: float | None  # CoM over the stance ankle (None if it never got there)


@dataclass
class Gait:
    """Events of a run."""

    touchdowns: list[tuple[int, str]]  # (sample index, foot), time order
    steps: list[Step]
    fall_index: int | None


def _edge_touchdowns(run: Run) -> list[tuple[int, str]]:
    """Fallback detector: rising edges of a foot's contact after MIN_SWING_S off the ground."""
    out = []
    dt = float(np.median(np.diff(run.t))) if run.t.size > 1 else 1e-3
    min_off = max(1, math.ceil(MIN_SWING_S / dt - 1e-9))
    for f in FEET:
        c = run.contact[f].astype(np.int8)
        rises = np.flatnonzero(np.diff(c) == 1) + 1
        falls = np.flatnonzero(np.diff(c) == -1) + 1
        for r in rises:
            before = falls[falls < r]
            # off since the start of the bag counts as off since sample 0
            off_since = before[-1] if before.size else (0 if c[0] == 0 else None)
            if off_since is not None and r - off_since >= min_off:
                out.append((int(r), f))
    return sorted(out)


def initial_stance(run: Run) -> str:
    """The stance foot at the start: the one ahead (an episode starts at its touch-down)."""
    ahead = run.skel.legs["right"].ankle[0, 0] >= run.skel.legs["left"].ankle[0, 0]
    return "right" if ahead else "left"


def touchdowns(run: Run) -> list[tuple[int, str]]:
    """Touch-downs (sample index, foot), detected as the walking controller detects them.

    The controller's own debounced SupportTracker is replayed over the recorded
    switches, so the bag's touch-downs are the episode's, tick for tick. The
    initial stance foot is the one ahead at the start (an episode starts at its
    touch-down). Without tfs_controller a plain edge detector stands in.
    """
    try:
        from tfs_controller.core.support import SupportTracker
    except ImportError:
        return _edge_touchdowns(run)
    tracker = SupportTracker(stance=FEET.index(initial_stance(run)))
    idx = {f: [i for i, p in enumerate(CONTACT_POINTS) if p.startswith(f + "_")] for f in FEET}
    switches = np.zeros((run.t.size, len(CONTACT_POINTS)))
    for f in FEET:
        switches[:, idx[f]] = run.contact_switches[:, idx[f]]
    dt = np.diff(run.t, prepend=run.t[0] - (run.t[1] - run.t[0] if run.t.size > 1 else 1e-3))
    out = []
    for i in range(run.t.size):
        if tracker.update(switches[i], float(dt[i])):
            out.append((i, FEET[tracker.stance]))
    return out


def fall_index(run: Run) -> int | None:
    """First sample where the hip is too low above the lowest sole corner or the trunk too tilted.

    The thresholds are the walking episode's (hip below 0.6 of its standing
    height, |pitch| > 0.8 rad, and for a 3D robot |roll| > 0.8 rad); the bag
    has no terrain, so the ground is taken at the lowest sole corner.
    """
    ground = np.min([np.minimum(leg.heel[:, 1], leg.toe[:, 1]) for leg in run.skel.legs.values()], axis=0)
    low = run.hip[:, 1] - ground < FALL_HIP_HEIGHT_FRACTION * standing_hip_height(run.robot)
    bad = low | (np.abs(run.pitch) > FALL_PITCH_RAD)
    if run.frontal is not None:  # the episode's roll limit is its pitch limit (core.episode_end)
        bad |= np.abs(run.frontal.roll) > FALL_PITCH_RAD
    hits = np.flatnonzero(bad)
    return int(hits[0]) if hits.size else None


def gait_events(run: Run) -> Gait:
    """Touch-downs, the steps between them (cut at a fall) and their X = 0 instants."""
    fall = fall_index(run)
    tds = [(i, f) for i, f in touchdowns(run) if fall is None or i < fall]
    steps = []
    for (i0, foot), (i1, nxt) in itertools.pairwise(tds):
        if nxt == foot:
            continue  # the same foot twice (a bounce): not a step
        stance_x = run.skel.legs[foot].ankle[i0:i1, 0]
        rel = run.com[i0:i1, 0] - stance_x
        cross = np.flatnonzero((rel[:-1] < 0.0) & (rel[1:] >= 0.0))
        x0 = None
        if cross.size:
            k = int(cross[0])  # linear interpolation between the two samples around the crossing
            a, b = rel[k], rel[k + 1]
            x0 = float(run.t[i0 + k] + (run.t[i0 + k + 1] - run.t[i0 + k]) * (-a / (b - a)))
        length = float(run.skel.legs[nxt].ankle[i1, 0] - run.skel.legs[foot].ankle[i1, 0])
        steps.append(Step(foot, i0, i1, float(run.t[i0]), float(run.t[i1]), float(run.vx[i0]), length, x0))
    return Gait(tds, steps, fall)


#: The Floquet multiplier is reported only from a return map that supports it: a slope fitted
#: through at least this many pairs that explains at least this share of their variance. A
#: converged walk's touch-down speeds differ by noise alone, and a slope fitted to noise is
#: anything (-3 to 1.2 over converged bags): it is withheld, with the reason.
MIN_FLOQUET_POINTS = 5
MIN_FLOQUET_R2 = 0.8


@dataclass
class ReturnMap:
    """Touch-down speed of step i+1 against step i, with a linear fit near the fixed point."""

    v: Array  # touch-down speeds, one per step
    fixed_point: float | None
    multiplier: float | None  # slope of the fit: the largest Floquet multiplier estimate; None if withheld
    fit_points: int
    r_squared: float | None = None  # of the fit the slope comes from
    slope: float | None = None  # that fit's slope, reported or not (the plot draws it)
    withheld: str | None = None  # why ``multiplier`` is None, when a fit was tried


def _r_squared(x: Array, y: Array, a: float, b: float) -> float:
    ss_tot = float(np.sum((y - np.mean(y)) ** 2))
    return 1.0 - float(np.sum((y - (a * x + b)) ** 2)) / ss_tot if ss_tot > 0 else 0.0


def return_map(steps: list[Step], min_points: int = 3) -> ReturnMap:
    """Fit v[i+1] = a v[i] + b over the pairs nearest the fixed point b / (1 - a).

    A first fit over all pairs locates the fixed point; the second uses the
    half of the pairs nearest it (at least MIN_FLOQUET_POINTS), where the map is
    closest to linear. A fit through pairs that hardly spread (a converged
    limit cycle) has no defined slope: the fixed point is then their mean.
    The slope is reported as the multiplier only when the fit has
    MIN_FLOQUET_POINTS pairs and an R^2 of MIN_FLOQUET_R2.
    """
    v = np.array([s.v_touchdown for s in steps])
    if v.size < min_points + 1:
        return ReturnMap(v, None, None, 0, withheld=f"{max(v.size - 1, 0)} return-map pairs, "
                         f"{MIN_FLOQUET_POINTS} needed" if v.size else None)
    x, y = v[:-1], v[1:]

    def fit(sel: NDArray[np.bool_]) -> tuple[float, float] | None:
        if np.ptp(x[sel]) < 1e-4:
            return None
        a, b = np.polyfit(x[sel], y[sel], 1)
        return float(a), float(b)

    everything = np.ones(x.size, dtype=bool)
    first = fit(everything)
    if first is None or abs(1.0 - first[0]) < 1e-9:
        return ReturnMap(v, float(np.mean(y)), None, int(x.size),
                         withheld=f"the touch-down speeds do not spread (range {np.ptp(x):.2g} m/s): no slope")
    star = first[1] / (1.0 - first[0])
    n = min(x.size, max(min_points, MIN_FLOQUET_POINTS, x.size // 2))
    near = np.zeros(x.size, dtype=bool)
    near[np.argsort(np.abs(x - star))[:n]] = True
    second = fit(near)
    sel = near if second is not None else everything
    a, b = second or first
    star = b / (1.0 - a) if abs(1.0 - a) > 1e-9 else star
    r2 = _r_squared(x[sel], y[sel], a, b)
    points = int(sel.sum())
    withheld = None
    if points < MIN_FLOQUET_POINTS:
        withheld = f"{points} pairs in the fit, {MIN_FLOQUET_POINTS} needed"
    elif r2 < MIN_FLOQUET_R2:
        withheld = (f"the fit explains R^2 {r2:.2f} of the scatter ({MIN_FLOQUET_R2:g} needed): the touch-down "
                    f"speeds vary by {np.ptp(x[sel]):.2g} m/s, noise rather than a return to the cycle")
    return ReturnMap(v, float(star), None if withheld else float(a), points, r2, float(a), withheld)


def stance_relative(run: Run, steps: list[Step], values: Array) -> list[tuple[Array, Array]]:
    """Per step: (time, value - stance ankle x), e.g. the centre of pressure from the stance ankle."""
    return [(run.t[s.i0:s.i1], values[s.i0:s.i1] - run.skel.legs[s.foot].ankle[s.i0:s.i1, 0]) for s in steps]


def centre_of_pressure(run: Run) -> tuple[Array, Array]:
    """Net centre of pressure x on the ground (NaN in flight) and the total vertical force.

    Per foot, the CoP on the sole plane follows from the wrench about the ankle:
    tau_y = (p_z - a_z) F_x - (p_x - a_x) F_z, with p_z the height of the
    foot's lowest sole corner. Feet combine as a force-weighted mean, which is
    the net CoP when both stand on one level.
    """
    num = np.zeros(run.t.size)
    fz_total = np.zeros(run.t.size)
    for f in FEET:
        leg = run.skel.legs[f]
        fx, fz = run.force[f][:, 0], run.force[f][:, 2]
        tau_y = run.torque[f][:, 1]
        sole_z = np.minimum(leg.heel[:, 1], leg.toe[:, 1]) - run.robot.foot.contact_radius_m
        ok = np.nan_to_num(fz) > MIN_FZ_N
        px = np.where(ok, leg.ankle[:, 0] + ((sole_z - leg.ankle[:, 1]) * fx - tau_y) / np.where(ok, fz, 1.0), 0.0)
        num += np.where(ok, px * fz, 0.0)
        fz_total += np.where(ok, fz, 0.0)
    cop = np.where(fz_total > MIN_FZ_N, num / np.where(fz_total > 0, fz_total, 1.0), np.nan)
    return cop, fz_total

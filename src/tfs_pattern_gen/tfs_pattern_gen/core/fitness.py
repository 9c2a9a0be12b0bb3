"""GAOFSF objectives, penalties and fitness (thesis eqs 3.12-3.27), for a whole population.

Everything is computed from one `plan_step` call on the (P, 19) population.
Readings of points the printed equations leave open (each also noted where
it is coded):

* The "walking step" is the single-support step ``s in [0, Ts]``; the centre
  line X = 0 is the vertical through the stance ankle, crossed by the CG at
  ``s = t_x``. Before / after ``t_x`` are the "-" / "+" parts (eqs 3.13, 3.16, 3.17).
* eq 3.14: the line is taken through ``(0, tau_min)`` and ``(Ts, tau_max)``
  (the printed slope has a sign lost); ``t_m`` is its zero.
* eq 3.22 (s2): the printed ``max(H_r - H_l - H_min, 0)`` can never fire for a
  swing foot above ground; its stated intent (swing height above H_min except
  at the phase switch) is ``max(H_min - height, 0)``, summed over the samples,
  samples within ``switch_window`` of lift-off / planned touch-down excluded.
* eqs 3.24-3.25: "within a small specified value" -> dead bands
  ``max(|L - L0| - tol, 0)``, ``max(|t2 - t_d| - tol, 0)``; a touch-down never
  reached in the window counts as the window's end.
* Units. The thesis states none, only that the weights were chosen to make
  the terms "about equally important" (3.2.2). Objective ``op1`` / ``op2``
  (the thesis's reading, config/gaofsf.yaml): SI, except op1's f2 in percent
  of Ts; with these the thesis's x_sym scores 1314 against its reported 1309
  (``tfs optimize --evaluate x_sym``). ``op1_walkable`` / ``op2_walkable``
  (the project's variant): velocities (eq 3.16) in cm/s, s2 and s4 in mm, s3
  in cm/s, s5 and the t_m terms of s1 in ms, plus the feasibility terms
  below (FitnessConfig.*_unit, p_feasibility).

Feasibility terms (ours, ``FitnessResult.feasibility``, added to the penalty
with weights ``p_feasibility``; zero in the thesis's op1 / op2). The planned motion is kinematic: it does not
ask whether a soft stance controller (eq 4.3) can realise it. The thesis
states what makes a pattern walkable with low gains (4.2, 4.5): "the pattern
does not involve any major system CG accelerations", uniform velocity,
swing-foot velocity "constrained before landing". Patterns the GA found
without these terms (e.g. the first flat_op1, slope_up10, slope_down10) met
every s_i but fell within 2 s: they land on a knee bent 0.6-0.9 rad beyond
its lock value c_k and straighten it in stance, lifting the CG 40-90 mm,
which a stance leg whose knee and ankle only steer angles (eq 4.3) cannot
do (the step's kinetic energy, m v^2 / 2 ~ 4 J at 0.45 m/s, is far less
than the m g dz ~ 15-30 J the lift needs): the robot stops and walks
backwards. So:

* f_land: touch-down knee flexion beyond c_k outside
  ``[land_knee_min_rad, land_knee_max_rad]`` (x_sym: 0.18 rad), in
  centi-radians. The upper bound is the lift above; the lower one because the
  stance knee's torque is what drives the stance hip angle (eq 4.3, line 2):
  a leg that lands straight is at the knee's hard stop at once, the knee can
  then only push into the stop, and the step coasts;
* f_rise: range of the CG height normal to the terrain over the step above
  ``cg_rise_max_m`` (x_sym: 11 mm), in mm;
* f_zmp: planned ZMP (eq 4.1) outside the stance foot-print, mean over the
  single-support step away from lift-off / touch-down (``switch_window``), in
  mm. The stance ankle's torque is bounded by the foot: a plan whose ZMP sits
  behind the heel (up-slope, CG far behind the ankle at touch-down) or ahead
  of the toe (down-slope) asks for an ankle torque the sole cannot transmit,
  the foot rocks onto its heel / toe and the robot rolls back / runs away.
  (The thesis's slope patterns keep only the *mean* ZMP inside, s1.)
* f_knee: the planned knee beyond its hard stop (``knee_stop_rad``, 0 = full
  extension, every robot file's knee range starts there) anywhere in the gait
  cycle, largest excursion, in centi-radians. The TFS knee hump (eq 3.6)
  with its harmonics C2..C5 can dip below c_k; the planned motion then
  computes a stance leg bent backwards. Such plans met every s_i and f_land /
  f_rise, but the stance ankle, which drives the stance knee angle (eq 4.3,
  line 3), then pushes a knee already on its stop: its toe-down torque sits
  at the foot's budget, the foot rocks onto its toe, the CG is braked behind
  the ankle and the robot falls backward (robots of README "Bring your own robot");
* f_land_rate: the swing knee's extension rate at the planned touch-down t2
  per unit of hip phase (``|dk/dt| / omega_h``, dimensionless, so it holds
  for robots of any size) above ``land_knee_rate_max`` (x_sym 0.176), in
  hundredths. The thesis wants the swing foot's velocity "constrained before
  landing"; the knee is what still moves then. A leg that lands while its
  knee still straightens fast hits its stop at the impact, the stance ankle
  answers with its whole toe-down budget and the robot stops and falls
  backward within a few steps (every pattern of 30 that fell had 0.22-0.61);
* Asymmetric patterns (4.3, tables 4.3-4.4): Category 1 is op1 with non-zero
  equivalent levels ``a_min``, ``b_min`` in s1 (sections ``asym1``). Those levels
  alone let the optimiser meet them with a symmetric end posture (|x-| 0.160 m,
  |x+| 0.165 m: no Category 1 pattern), so ``asym1_walkable`` adds a third level
  to s1, ``end_asym_min_m``: | |x+| - |x-| | (eq 3.17) at least that much, in mm
  (x_asym1 plans 0.065 m, x_asym2 0.062, x_sym 0.017). Category 2
  gives f3 two speeds, V_B1 before X = 0 and V_B2 (``speed_after_m_s``) after,
  and adds "Op2: f5", the end-posture symmetry of eq 3.17, as op1's fourth term
  (a fourth weight in ``w``, section ``asym2``; ``f5_unit``).
* s3 uses its own, smaller window ``s3_window`` (the swing foot must not
  dart backward right after lift-off either: it is still at the ground).

3D robots (thesis 6.2, table 6.1): core/fitness_3d.py scores the 19 sagittal genes of a 24-gene
chromosome with `evaluate_plan` on the same planned step and adds f4 (eq 3.19) and its frontal
feasibility terms; a 3D section's ``frontal`` block is its, `load_config` leaves it out.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import ArrayLike, NDArray

from mujoco_bridge.core.errors import ConfigError
from tfs_pattern_gen.core.planned_motion import PlannedStep, RobotLike, plan_step
from tfs_pattern_gen.core.tfs import I_T2, SL_A, SL_B, SL_C, leg_trajectory

CONFIG_PATH = Path(__file__).resolve().parent.parent / "config" / "gaofsf.yaml"
Array = NDArray[np.float64]


@dataclass(frozen=True)
class FitnessConfig:
    """Objective code, targets and weights (defaults: config/gaofsf.yaml)."""

    objective: str = "op1"  # objective code: "op1" (symmetry) or "op2" (robustness)
    step_length_m: float = 0.33
    speed_m_s: float = 0.45  # V_B1 = V_B2
    speed_after_m_s: float | None = None  # V_B2 for asymmetric patterns (op1 f3)
    w: tuple[float, ...] = (10.0, 10.0, 10.0)
    p: tuple[float, ...] = (60.0, 20.0, 20.0, 20.0, 70.0)
    c_max: float = 1400.0
    h_min_m: float = 0.02
    a_min: float = 0.0
    a_max: float = 1.0
    b_min: float = 0.0
    b_max: float = 0.05
    # Ours (Category 1, module docstring): a least end-posture asymmetry | |x+| - |x-| | in s1.
    end_asym_min_m: float = 0.0
    end_asym_unit: float = 1000.0  # mm
    step_tol_m: float = 0.005
    touchdown_tol_s: float = 0.005
    switch_window: float = 0.15  # fraction of Ts at each end of the step left out of s2 and s3
    n_samples: int = 80
    extend: float = 0.3
    # Unit factors (SI value x factor) so the thesis weights balance the terms:
    velocity_unit: float = 100.0  # eq 3.16 in cm/s
    s2_unit: float = 1000.0  # eq 3.22 in mm (summed over samples)
    s3_unit: float = 100.0  # eq 3.23 in cm/s
    s1_f2_unit: float = 1000.0  # the f2 (t_m) terms of eq 3.20 in ms
    f2_percent_of_step: bool = False  # op1 f2 (eq 3.14) in % of Ts (True) or in s
    s4_unit: float = 1000.0  # eq 3.24 in mm
    s5_unit: float = 1000.0  # eq 3.25 in ms
    f5_unit: float = 1.0  # op1's fourth term (eq 3.17, Category 2): m (walkable: mm)
    # Feasibility terms (module docstring): limits, units and weights.
    land_knee_min_rad: float = 0.0
    land_knee_max_rad: float = 0.25
    cg_rise_max_m: float = 0.02
    s3_window: float | None = None  # None: switch_window
    land_knee_unit: float = 100.0  # centi-radians
    cg_rise_unit: float = 1000.0  # mm
    zmp_margin_m: float = 0.0  # f_zmp: tolerated ZMP excursion beyond the foot-print edge
    zmp_unit: float = 1000.0  # mm
    knee_stop_rad: float = 0.0  # f_knee: the knee's hard stop (full extension)
    knee_stop_unit: float = 100.0  # centi-radians
    land_knee_rate_max: float = 1.0e9  # f_land_rate: |knee rate| / omega_h at the touch-down
    land_knee_rate_unit: float = 100.0  # hundredths
    p_feasibility: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)  # f_land, f_rise, f_zmp, f_knee, f_land_rate

    def __post_init__(self) -> None:
        if self.objective not in ("op1", "op2"):
            raise ValueError(f"objective must be op1 or op2, got {self.objective!r}")
        n_terms = 4 if self.objective == "op1" else 3
        if len(self.w) not in (3, n_terms):
            raise ValueError(f"{self.objective} takes 3 weights{' or 4 (+ f5, table 4.4)' if n_terms == 4 else ''}, "
                             f"got {len(self.w)}")


@dataclass(frozen=True)
class FitnessResult:
    """Per-individual values, arrays (P,) or (P, k)."""

    fitness: Array
    objective: Array  # f = sum w_i f_i (eq 3.12)
    penalty: Array  # P = sum p_i s_i (eq 3.26)
    f: Array  # (P, 3), or (P, 4) for op1 with f5 (table 4.4)
    s: Array  # (P, 5)
    step_length_m: Array
    touchdown_error_s: Array
    feasibility: Array | None = None  # (P, 5): f_land, f_rise, f_zmp, f_knee, f_land_rate (module docstring)


OBJECTIVES = ("op1", "op2", "op1_walkable", "op2_walkable")
FEASIBILITY_NAMES = ("f_land", "f_rise", "f_zmp", "f_knee", "f_land_rate")
WALKABLE = "_walkable"


# Length limits of the config, chosen for NUSBIP-I's 0.6 m leg; `scaled_to_leg` rescales them.
REFERENCE_LEG_M = 0.6
LENGTH_LIMITS = ("h_min_m", "cg_rise_max_m", "step_tol_m", "zmp_margin_m")


def scaled_to_leg(cfg: FitnessConfig, leg_length_m: float) -> FitnessConfig:
    """``cfg`` with its length limits (swing clearance, CG rise, step tolerance, ZMP margin) scaled
    by ``leg_length_m / REFERENCE_LEG_M``: a 20 mm clearance is x_sym's on a 0.6 m leg, but a
    third of the whole swing height of a 0.2 m (HOAP-I size) leg."""
    k = leg_length_m / REFERENCE_LEG_M
    return replace(cfg, **{name: getattr(cfg, name) * k for name in LENGTH_LIMITS})


def objective_code(objective: str) -> str:
    """The thesis's objective code (op1 / op2) of an objective name (``op1_walkable`` -> op1)."""
    return objective.removesuffix(WALKABLE)


def load_config(
    objective: str, path: Path | None = None, section: str | None = None, **overrides: Any
) -> FitnessConfig:
    """Weights and units of an objective (``OBJECTIVES``) from the YAML, with keyword overrides.

    ``section`` picks another weight set (e.g. ``op2_down``, table 4.6); default: the objective
    code's. A walkable objective reads the section's ``_walkable`` twin and the ``walkable`` block.
    """
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    code = objective_code(objective)
    walkable = objective != code
    data = yaml.safe_load((path or CONFIG_PATH).read_text(encoding="utf-8"))
    name = (section or code) + (WALKABLE if walkable else "")
    if name not in data["fitness"]:
        known = sorted(k for k in data["fitness"] if k not in ("common", "walkable") and not k.endswith(WALKABLE))
        raise ConfigError(str(path or CONFIG_PATH), f"fitness.{name}",
                          f"no such weight section (--weights: one of {', '.join(known)})")
    values = dict(data["fitness"]["common"])
    if walkable:
        values.update(data["fitness"]["walkable"])
    values.update(data["fitness"][name])
    values.pop("frontal", None)  # a 3D section's frontal block (core/fitness_3d.py reads it)
    values.update({k: v for k, v in overrides.items() if v is not None})
    for key in ("w", "p", "p_feasibility"):
        if key not in values:
            continue
        values[key] = tuple(float(v) for v in values[key])
    return FitnessConfig(objective=code, **values)


def _split_masks(plan: PlannedStep) -> tuple[NDArray[np.bool_], NDArray[np.bool_], Array]:
    """Samples of the step before / after the CG crosses X = 0."""
    ts = plan.step_period_s
    cross = np.where(np.isfinite(plan.cg_cross_s), plan.cg_cross_s, 0.5 * ts)
    step = plan.in_step[None, :]
    before = step & (plan.s[None, :] < cross[:, None])
    after = step & ~before
    return before, after, cross


def _velocity_deviation(v: Array, before: NDArray, after: NDArray, vb1: float, vb2: float) -> Array:
    """eq 3.16: RMS deviation from V_B1 before X = 0 plus from V_B2 after."""
    def rms(mask: NDArray, target: float) -> Array:
        n = np.maximum(mask.sum(axis=1), 1)
        return np.sqrt((np.where(mask, (v - target) ** 2, 0.0)).sum(axis=1) / n)
    return rms(before, vb1) + rms(after, vb2)



def objectives(plan: PlannedStep, cfg: FitnessConfig) -> Array:
    """f_1..f_3 of the objective code, (P, 3); op1 with four weights adds f5 (eq 3.17), (P, 4)."""
    before, after, _ = _split_masks(plan)
    tau = plan.ankle_torque
    vb1 = cfg.speed_m_s
    vb2 = cfg.speed_after_m_s if cfg.speed_after_m_s is not None else vb1
    if cfg.objective == "op1":
        # eq 3.13: angular momentum of the stance-ankle torque before / after X = 0.
        s_minus = np.where(before, tau, 0.0).sum(axis=1) * plan.dt
        s_plus = np.where(after, tau, 0.0).sum(axis=1) * plan.dt
        f1 = np.abs(np.abs(s_plus) - np.abs(s_minus))
        # eq 3.14: zero of the line through (0, tau_min) and (Ts, tau_max).
        step = plan.in_step[None, :]
        tmin = np.where(step, tau, np.inf).min(axis=1)
        tmax = np.where(step, tau, -np.inf).max(axis=1)
        ts = plan.step_period_s
        span = np.where(tmax - tmin > 0, tmax - tmin, 1.0)
        t_m = -tmin * ts / span
        f2 = np.abs(t_m - 0.5 * ts) * (100.0 / ts if cfg.f2_percent_of_step else 1.0)
        f3 = cfg.velocity_unit * _velocity_deviation(plan.trunk_vel_x, before, after, vb1, vb2)  # eq 3.16
        if len(cfg.w) == 4:  # table 4.4: "Op1: f1, f2, f3 + Op2: f5"
            return np.stack([f1, f2, f3, cfg.f5_unit * _end_posture_asymmetry(plan)], axis=1)
    else:
        f1 = cfg.velocity_unit * _velocity_deviation(plan.trunk_vel_x, before, after, vb1, vb1)  # eq 3.16, V_B1 = V_B2
        f2 = _end_posture_asymmetry(plan)
        f3 = np.abs(_mean_zmp(plan) - plan.foot_center_x)  # eq 3.18
    return np.stack([f1, f2, f3], axis=1)


def objective_names(n_terms: int) -> tuple[str, ...]:
    """Names of the columns of ``FitnessResult.f``: f1-f3, and f5 (eq 3.17) as op1's fourth."""
    return ("f1", "f2", "f3", "f5")[:n_terms]


def _end_posture_asymmetry(plan: PlannedStep) -> Array:
    """eq 3.17: | |x+| - |x-| |, the CG's distance from X = 0 at the end and the start of the step (m)."""
    first = np.argmax(plan.in_step)
    last = np.nonzero(plan.in_step)[0][-1]
    return np.abs(np.abs(plan.cg_pos[:, 0, last]) - np.abs(plan.cg_pos[:, 0, first]))


def _mean_zmp(plan: PlannedStep) -> Array:
    step = plan.in_step[None, :]
    return np.where(step, plan.zmp_x, 0.0).sum(axis=1) / plan.in_step.sum()


def penalties(plan: PlannedStep, f: Array, cfg: FitnessConfig) -> Array:
    """s_1..s_5 (eqs 3.20-3.25), (P, 5)."""
    if cfg.objective == "op1":  # eq 3.20: symmetry level
        s1 = (np.maximum(f[:, 0] - cfg.a_max, 0) + np.maximum(cfg.a_min - f[:, 0], 0)
              + cfg.s1_f2_unit * (np.maximum(f[:, 1] - cfg.b_max, 0) + np.maximum(cfg.b_min - f[:, 1], 0)))
        if cfg.end_asym_min_m > 0:
            s1 = s1 + cfg.end_asym_unit * np.maximum(cfg.end_asym_min_m - _end_posture_asymmetry(plan), 0)
    else:  # eq 3.21: mean ZMP inside the stance foot-print
        s1 = np.maximum(np.abs(_mean_zmp(plan) - plan.foot_center_x) - 0.5 * plan.foot_length_x, 0)
    ts = plan.step_period_s

    def window(frac: float) -> NDArray[np.bool_]:
        return plan.in_step & (plan.s > frac * ts) & (plan.s < (1 - frac) * ts)

    inner = window(cfg.switch_window)
    # eq 3.22 (intent; see module docstring), summed over the samples as the thesis's loop does.
    s2 = cfg.s2_unit * np.where(inner[None, :], np.maximum(cfg.h_min_m - plan.swing_height, 0), 0).sum(axis=1)
    # eq 3.23: swing foot moving backward, away from lift-off / touch-down.
    inner3 = window(cfg.switch_window if cfg.s3_window is None else cfg.s3_window)
    s3 = cfg.s3_unit * np.where(inner3[None, :], np.maximum(-plan.swing_vel_t, 0), 0).max(axis=1)
    # eq 3.24, dead band step_tol.
    length = np.where(np.isfinite(plan.step_length_m), plan.step_length_m, 0.0)
    s4 = cfg.s4_unit * np.maximum(np.abs(length - cfg.step_length_m) - cfg.step_tol_m, 0)
    # eq 3.25: |t2 - t_d|, t_d at the window end when the foot never lands.
    td_err = np.where(np.isfinite(plan.touchdown_error_s), plan.touchdown_error_s, plan.s[-1] - ts)
    s5 = cfg.s5_unit * np.maximum(np.abs(td_err) - cfg.touchdown_tol_s, 0)
    return np.stack([s1, s2, s3, s4, s5], axis=1)


def feasibility(plan: PlannedStep, x: Array, omega_h: float, slope_rad: float, cfg: FitnessConfig) -> Array:
    """f_land, f_rise, f_zmp, f_knee, f_land_rate (module docstring), (P, 5)."""
    # Swing (right) knee at its planned touch-down t2, beyond its lock value c_k.
    right = leg_trajectory(x, omega_h, x[:, I_T2, None])
    land = right.knee[:, 0]
    f_land = cfg.land_knee_unit * (np.maximum(land - cfg.land_knee_max_rad, 0)
                                   + np.maximum(cfg.land_knee_min_rad - land, 0))
    # CG height normal to the terrain over the single-support step.
    h = -np.sin(slope_rad) * plan.cg_pos[:, 0] + np.cos(slope_rad) * plan.cg_pos[:, 1]
    step = plan.in_step[None, :]
    rise = np.where(step, h, -np.inf).max(axis=1) - np.where(step, h, np.inf).min(axis=1)
    f_rise = cfg.cg_rise_unit * np.maximum(rise - cfg.cg_rise_max_m, 0)
    # ZMP outside the stance foot-print, mean over the inner single-support step.
    ts = plan.step_period_s
    inner = plan.in_step & (plan.s > cfg.switch_window * ts) & (plan.s < (1 - cfg.switch_window) * ts)
    out = np.maximum(np.abs(plan.zmp_x - plan.foot_center_x) - 0.5 * plan.foot_length_x - cfg.zmp_margin_m, 0)
    out = np.where(np.isfinite(out), out, 1.0)
    f_zmp = cfg.zmp_unit * np.where(inner[None, :], out, 0).sum(axis=1) / max(int(inner.sum()), 1)
    # Knee beyond its stop anywhere in the cycle (the stance leg's is what the plan walks on).
    cycle = np.linspace(0.0, 2.0 * ts, 2 * cfg.n_samples, endpoint=False)
    knee = leg_trajectory(x, omega_h, np.broadcast_to(cycle, (x.shape[0], cycle.size)))
    f_knee = cfg.knee_stop_unit * np.maximum(cfg.knee_stop_rad - (knee.knee_offset + knee.knee).min(axis=1), 0)
    # Swing knee rate at the planned touch-down, per unit of hip phase.
    f_land_rate = cfg.land_knee_rate_unit * np.maximum(np.abs(right.knee_d[:, 0]) / omega_h
                                                       - cfg.land_knee_rate_max, 0)
    return np.stack([f_land, f_rise, f_zmp, f_knee, f_land_rate], axis=1)


def evaluate(
    x: ArrayLike, omega_h: float, robot: RobotLike, slope_rad: float, cfg: FitnessConfig
) -> FitnessResult:
    """Fitness eq 3.27 for a population (P, 19): ``C_max - f - P``, or 0 for a standing-still pattern."""
    x = np.atleast_2d(np.asarray(x, dtype=float))
    return evaluate_plan(plan_step(x, omega_h, robot, slope_rad, cfg.n_samples, cfg.extend), x, omega_h,
                         slope_rad, cfg)


def evaluate_plan(
    plan: PlannedStep, x: Array, omega_h: float, slope_rad: float, cfg: FitnessConfig
) -> FitnessResult:
    """`evaluate` on a planned step already computed (``plan_step(x, ...)`` with cfg's n_samples and
    extend); the 3D fitness (core/fitness_3d.py) adds its frontal terms to the same plan."""
    f = objectives(plan, cfg)
    s = penalties(plan, f, cfg)
    obj = f @ np.asarray(cfg.w, dtype=float)  # eq 3.12
    feas = feasibility(plan, x, omega_h, slope_rad, cfg)
    weights = np.zeros(feas.shape[1])
    weights[: len(cfg.p_feasibility)] = cfg.p_feasibility  # a shorter list leaves the later terms off
    pen = s @ np.asarray(cfg.p, dtype=float) + feas @ weights  # eq 3.26 + ours
    still = (np.abs(x[:, SL_A]).sum(1) == 0) | (np.abs(x[:, SL_B]).sum(1) == 0) | (np.abs(x[:, SL_C]).sum(1) == 0)
    fitness = np.where(still, 0.0, cfg.c_max - obj - pen)  # eq 3.27
    fitness = np.where(np.isfinite(fitness), fitness, 0.0)
    return FitnessResult(fitness, obj, pen, f, s, plan.step_length_m, plan.touchdown_error_s, feas)


@dataclass(frozen=True)
class GeneBounds:
    """Per-gene search bounds; t1, t2 given as fractions of Ts in the YAML."""

    lower: Array
    upper: Array
    names: tuple[str, ...] = field(default=())


GENE_NAMES = tuple([f"A{i}" for i in range(1, 6)] + [f"B{i}" for i in range(1, 6)]
                   + [f"C{i}" for i in range(1, 6)] + ["c_h", "c_k", "t1", "t2"])


def load_bounds(objective: str, omega_h: float, path: Path | None = None) -> GeneBounds:
    """Gene bounds for an objective (its code's, then its own section's); t1/t2 in seconds at omega_h."""
    data = yaml.safe_load((path or CONFIG_PATH).read_text(encoding="utf-8"))
    b = dict(data["bounds"]["common"])
    b.update(data["bounds"].get(objective_code(objective), {}) or {})
    if objective != objective_code(objective):
        b.update(data["bounds"].get(objective, {}) or {})
    lo, hi = np.empty(19), np.empty(19)
    for i, name in enumerate(GENE_NAMES):
        lo[i], hi[i] = (float(v) for v in b[name])
    ts = np.pi / omega_h
    lo[17:] *= ts
    hi[17:] *= ts
    if np.any(lo > hi):
        raise ValueError("gene bounds: lower > upper")
    return GeneBounds(lo, hi, GENE_NAMES)

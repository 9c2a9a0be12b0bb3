"""Supervisor core (thesis ch. 5): events, method 1/2 decisions, look-up table, slope estimate, scenarios."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.scenario import load_scenario
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.core.slope_adaptation import SlopeModel, SlopeRange, fit_cubic, sensed_slope
from tfs_controller.core.step_length import (
    LegGeometry,
    Method2Table,
    PhaseShift,
    StepKinematics,
    equal_scale_for_step_length,
    solve_method2,
)
from tfs_controller.core.supervisor import (
    POSTURE_STEP_DOWN_RAD,
    POSTURE_STEP_RAD,
    GaitEvent,
    GaitEventDetector,
    Supervisor,
)
from tfs_controller.core.support import LEFT, RIGHT
from tfs_controller.episode import make_supervisor, run_episode
from tfs_pattern_gen.core.pattern_file import load_pattern

GEO = LegGeometry(0.3, 0.3)


@pytest.fixture(scope="module")
def x_sym():
    return load_pattern("x_sym").pattern


@pytest.fixture(scope="module")
def kin(x_sym):
    return StepKinematics(x_sym, GEO)


def _event(kind: str, stance: int = RIGHT, q: tuple[float, ...] = (0.0,) * 6, since: float = 0.0) -> GaitEvent:
    return GaitEvent(kind, 1.0, stance, q, 0.0, since)  # type: ignore[arg-type]


# --- look-up table (eqs 5.7-5.15) ----------------------------------------------------------

def test_nominal_step_matches_reading_notes(kin):
    u, s = kin.natural_landing(1.0, 1.0, after_u=0.3 * kin.ts)
    assert s == pytest.approx(0.301, abs=0.002)  # reading-notes section 1
    assert float(kin.step_time(u)) == pytest.approx(0.44, abs=0.01)  # lands at t2


def test_method2_equal_scales_is_the_nominal_step(kin):
    e = solve_method2(kin, 0.301, 1.0, 0.01)
    assert e is not None
    assert e.r_ii == pytest.approx(1.0, abs=0.02)
    assert e.t_hat_s == pytest.approx(0.44, abs=0.01)


def test_method2_bigger_stance_scale_needs_smaller_swing_scale_and_lands_earlier(kin):
    table = Method2Table(kin)
    rows = table.rows(0.3, [1.25, 1.17, 1.08, 1.0], 0.01)
    assert all(r is not None for r in rows)
    r_ii = [r.r_ii for r in rows]  # type: ignore[union-attr]
    t_hat = [r.t_hat_s for r in rows]  # type: ignore[union-attr]
    assert r_ii == sorted(r_ii) and t_hat == sorted(t_hat)  # as table 5.5
    for r in rows:  # the selected pair meets both constraints at the landing (5.11, 5.12)
        u = kin.u_of_step_time(r.t_hat_s)  # type: ignore[union-attr]
        j = int(np.argmin(np.abs(kin.u - u)))
        assert kin.step_length(r.r_i, r.r_ii)[j] == pytest.approx(0.3, abs=0.01)  # type: ignore[union-attr]
        assert abs(kin.landing_gap(r.r_i, r.r_ii)[j]) < 0.005  # type: ignore[union-attr]


def test_equal_scale_for_step_length(kin):
    r = equal_scale_for_step_length(kin, 0.3)
    assert r is not None and r == pytest.approx(1.0, abs=0.02)
    assert equal_scale_for_step_length(kin, 0.36) > r  # type: ignore[operator]


def test_phase_shift_function_is_monotonic_and_bounded(kin):
    ps = PhaseShift(kin, 1.0)
    assert ps(-10.0) == 0.0 and ps(10.0) == pytest.approx(kin.ts)
    values = [ps(p) for p in np.linspace(ps.p.min(), ps.p.max(), 20)]
    assert values == sorted(values)


# --- slope estimate (eq 5.18) ---------------------------------------------------------------

@pytest.mark.parametrize("deg", [-8.0, -5.0, 0.0, 10.0])
def test_sensed_slope_from_known_ankles(deg):
    # Straight legs: ankle at (-0.6 sin h, -0.6 cos h) from the hip. Rear hip +0.3 rad; the front
    # hip angle that puts its ankle on the line at `deg` through the rear ankle.
    leg = 0.6
    rear = (leg * -math.sin(0.3), -leg * math.cos(0.3))
    a = math.radians(deg)
    # Solve for the front hip h (negative: ahead) with the ankle on the slope line.
    hs = np.linspace(-0.8, 0.0, 80001)
    x, z = -leg * np.sin(hs), -leg * np.cos(hs)
    h = float(hs[np.argmin(np.abs((z - rear[1]) - np.tan(a) * (x - rear[0])))])
    got = sensed_slope(0.3, 0.0, h, 0.0, 0.0, GEO)
    assert math.degrees(got) == pytest.approx(deg, abs=0.05)
    # A trunk pitch does not change the sensed slope when the joint angles absorb it.
    assert math.degrees(sensed_slope(0.3 - 0.1, 0.0, h - 0.1, 0.0, 0.1, GEO)) == pytest.approx(deg, abs=0.05)


def test_cubic_fit_recovers_a_cubic():
    xs = [2.0, 5.0, 8.0, 11.0, 15.0]
    coef, res = fit_cubic(xs, [1e-4 * x**3 - 2e-3 * x**2 + 0.01 * x + 0.05 for x in xs])
    assert coef == pytest.approx([1e-4, -2e-3, 0.01, 0.05], abs=1e-9) and res < 1e-9


# --- supervisor decisions on synthetic events ------------------------------------------------

def test_method1_applies_at_midstance_only(x_sym):
    sup = Supervisor(x_sym, GEO)
    sup.set("step_scale", 0.8)
    assert sup.on_touchdown(_event("touchdown")) == {}
    assert sup.on_midstance(_event("midstance", since=0.36)) == {"R_I": 0.8, "R_II": 0.8}
    assert sup.phase_shift_s is not None and 0.0 <= sup.phase_shift_s <= x_sym.step_period_s
    assert sup.on_midstance(_event("midstance", since=0.36)) == {}  # once


def test_method1_at_touchdown(x_sym):
    sup = Supervisor(x_sym, GEO)
    sup.set("step_scale_at", "touchdown")
    sup.set("step_scale", 1.2)
    assert sup.on_midstance(_event("midstance", since=0.36)) == {}
    assert sup.on_touchdown(_event("touchdown")) == {"R_I": 1.2, "R_II": 1.2}


def test_method2_sequence(x_sym):
    sup = Supervisor(x_sym.with_changes(R_I=1.3, R_II=1.3), GEO)
    sup.set("fixed_steps", 3)
    sup.set("step_length_m", 0.3)
    sup.set("step_scale", 1.1)  # waits for the constrained steps
    r_i = []
    for _ in range(3):
        d = sup.on_touchdown(_event("touchdown"))
        assert d["R_I"] == d["R_II"]
        r_i.append(d["R_I"])
        m = sup.on_midstance(_event("midstance", since=0.3))
        assert set(m) == {"R_II"}
    assert r_i == sorted(r_i, reverse=True) and r_i[-1] == pytest.approx(1.0, abs=0.02)
    assert sup.pattern.R_I == pytest.approx(sup.pattern.R_II)  # walk until R_I = R_II
    assert sup.on_touchdown(_event("touchdown")) == {}
    assert sup.on_midstance(_event("midstance", since=0.3)) == {"R_I": 1.1, "R_II": 1.1}


def test_slope_adaptation_sets_offsets_on_a_sensed_slope(x_sym):
    model = SlopeModel("x_sym", SlopeRange(2, 15, (0, 0, -0.01, 0.0), (0, 0, 0.02, 0.0)), None)
    sup = Supervisor(x_sym, GEO, model)
    # Right foot just landed about 10 degrees up from the left (straight legs): eq 5.18 at touch-down.
    q = (0.3, 0.0, 0.0, -0.65, 0.0, 0.0)
    alpha = sensed_slope(0.3, 0.0, -0.65, 0.0, 0.0, GEO)
    assert sup.on_touchdown(_event("touchdown", RIGHT, q)) == {}  # decided once the foot lies flat
    # X = 0: the right sole lies on the slope (hip + knee + ankle = -alpha): both readings agree.
    d = sup.on_midstance(_event("midstance", RIGHT, (0.0, 0.0, 0.0, 0.0, 0.0, -alpha), since=0.3))
    a = math.degrees(alpha)
    assert sup.slope_rad == pytest.approx(alpha)
    # The posture moves toward the regression's (c_h, c_k) by at most POSTURE_STEP_RAD per X = 0.
    target = (-0.01 * a, 0.02 * a)
    flat = x_sym.effective_chromosome()[15:17]
    assert d["c_h_rad"] == pytest.approx(flat[0] + max(target[0] - flat[0], -POSTURE_STEP_RAD[0]))
    assert d["c_k_rad"] == pytest.approx(flat[1] + min(target[1] - flat[1], POSTURE_STEP_RAD[1]))
    steps = 1
    while d:
        sup.on_touchdown(_event("touchdown", RIGHT, (0.3, 0.0, 0.0, -0.65, 0.0, 0.0)))
        d = sup.on_midstance(_event("midstance", RIGHT, (0.0, 0.0, 0.0, 0.0, 0.0, -alpha), since=0.3))
        steps += 1
    x = sup.pattern.effective_chromosome()
    assert (x[15], x[16]) == pytest.approx(target) and 2 <= steps <= 4


def test_downhill_posture_moves_both_genes_together(x_sym):
    """Downhill c_h, c_k move along the straight line to the slope's posture (c_h at most
    POSTURE_STEP_DOWN_RAD a step) and arrive together (uphill: the test above, each by its own limit)."""
    down = SlopeRange(-15, -2, (0, 0, 0.02, 0.0), (0, 0, -0.02, 0.0))  # -15 deg: (-0.3, 0.3)
    sup = Supervisor(x_sym, GEO, SlopeModel("x_sym", None, down))
    flat = tuple(float(v) for v in x_sym.effective_chromosome()[15:17])
    target = (-0.3, 0.3)
    path = [flat]
    for _ in range(20):
        ev = GaitEvent("midstance", 1.0, RIGHT, (0.0,) * 6, 0.0, 0.3, landing_sole_rad=math.radians(-15.0))
        d = sup.on_midstance(ev)
        if not d:
            break
        path.append((d["c_h_rad"], d["c_k_rad"]))
    assert path[-1] == pytest.approx(target)
    assert len(path) - 1 == math.ceil((flat[0] - target[0]) / POSTURE_STEP_DOWN_RAD - 1e-9)
    for (h0, _), (h1, k1) in itertools.pairwise(path):
        assert abs(h1 - h0) <= POSTURE_STEP_DOWN_RAD + 1e-12
        # on the straight line from the flat posture to the slope's
        assert (k1 - flat[1]) * (target[0] - flat[0]) == pytest.approx((h1 - flat[0]) * (target[1] - flat[1]))


def test_slope_adaptation_ignores_a_heel_strike_reading_on_flat(x_sym):
    model = SlopeModel("x_sym", SlopeRange(2, 15, (0, 0, -0.01, 0.0), (0, 0, 0.02, 0.0)), None)
    sup = Supervisor(x_sym, GEO, model)
    sup.on_touchdown(_event("touchdown", RIGHT, (0.3, 0.0, 0.0, -0.65, 0.0, 0.0)))  # eq 5.18: ~10 deg
    assert sup.on_midstance(_event("midstance", RIGHT, since=0.3)) == {}  # but the sole lies flat
    assert sup.slope_rad == 0.0
    # A stumble (a 5 cm step) gives no slope reading at all.
    sup.on_touchdown(_event("touchdown", LEFT, (-0.05, 0.0, 0.0, 0.05, 0.0, 0.0)))
    assert sup.on_midstance(_event("midstance", LEFT, (0.0, 0.0, -0.17, 0.0, 0.0, 0.0), since=0.3)) == {}


def test_slope_adaptation_takes_the_landing_reading_first(x_sym):
    """A flat-foot landing reading decides alone: it reads the surface even when the foot later rocks."""
    model = SlopeModel("x_sym", SlopeRange(2, 15, (0, 0, -0.01, 0.0), (0, 0, 0.02, 0.0)), None)
    sup = Supervisor(x_sym, GEO, model)
    sup.on_touchdown(_event("touchdown", RIGHT, (0.3, 0.0, 0.0, -0.65, 0.0, 0.0)))
    rocking = (0.0, 0.0, 0.0, 0.0, 0.0, -0.5)  # sole at X = 0 turned 29 deg: the foot rocks on its heel
    ev = GaitEvent("midstance", 1.0, RIGHT, rocking, 0.0, 0.3, landing_sole_rad=math.radians(12.0))
    d = sup.on_midstance(ev)
    assert d["c_h_rad"] < x_sym.effective_chromosome()[15] and sup.slope_rad == pytest.approx(math.radians(12.0))
    # On level ground a level landing reading keeps the flat posture, whatever eq 5.18 read.
    flat = Supervisor(x_sym, GEO, model)
    flat.on_touchdown(_event("touchdown", RIGHT, (0.3, 0.0, 0.0, -0.65, 0.0, 0.0)))
    ev = GaitEvent("midstance", 1.0, RIGHT, rocking, 0.0, 0.3, landing_sole_rad=math.radians(0.5))
    assert flat.on_midstance(ev) == {} and flat.slope_rad == 0.0


def test_slope_adaptation_from_two_touchdowns_while_the_foot_rocks_uphill(x_sym):
    """No landing reading, the sole at X = 0 turned beyond eq 5.18: two agreeing touch-downs decide."""
    model = SlopeModel("x_sym", SlopeRange(2, 15, (0, 0, -0.01, 0.0), (0, 0, 0.02, 0.0)), None)
    sup = Supervisor(x_sym, GEO, model)
    rocking = (0.0, 0.0, 0.0, 0.0, 0.0, -0.5)
    alpha = sensed_slope(0.3, 0.0, -0.65, 0.0, 0.0, GEO)
    sup.on_touchdown(_event("touchdown", RIGHT, (0.3, 0.0, 0.0, -0.65, 0.0, 0.0)))
    assert sup.on_midstance(_event("midstance", RIGHT, rocking, since=0.3)) == {}  # one reading only
    sup.on_touchdown(_event("touchdown", LEFT, (-0.65, 0.0, 0.0, 0.3, 0.0, 0.0)))
    d = sup.on_midstance(_event("midstance", LEFT, (0.0, 0.0, -0.5, 0.0, 0.0, 0.0), since=0.3))
    assert set(d) == {"c_h_rad", "c_k_rad"} and sup.slope_rad == pytest.approx(alpha)


def test_detector_touchdown_and_midstance():
    det = GaitEventDetector(GEO, 0.25)
    assert det.update(0.0, RIGHT, [0.0, 0, 0, -0.2, 0, 0], 0.0) is None  # stance ankle ahead: X < 0
    ev = det.update(0.1, RIGHT, [0.0, 0, 0, 0.05, 0, 0], 0.0)  # X crosses 0
    assert ev is not None and ev.kind == "midstance" and ev.since_touchdown_s == pytest.approx(0.1)
    assert det.update(0.2, RIGHT, [0.0, 0, 0, -0.2, 0, 0], 0.0) is None
    ev = det.update(0.3, LEFT, [-0.2, 0, 0, 0.2, 0, 0], 0.0)
    assert ev is not None and ev.kind == "touchdown" and ev.step_period_s == pytest.approx(0.3)


# --- scenarios -----------------------------------------------------------------------------------

def _write(tmp_path: Path, text: str) -> str:
    p = tmp_path / "s.yaml"
    p.write_text(text)
    return str(p)


def test_scenario_parameter_changes(tmp_path):
    sc = load_scenario(_write(tmp_path, """
name: t
pattern: x_sym
parameter_changes:
  - {t_s: 2.0, node: /tfs_supervisor, name: step_scale, value: 0.8}
  - {t_s: 1.0, node: /tfs_pattern_gen, name: omega_h_rad_s, value: 4}
supervisor: false
"""))
    assert [c.t_s for c in sc.parameter_changes] == [1.0, 2.0]
    assert sc.parameter_changes[0].value == 4.0 and sc.supervisor is False
    assert load_scenario("walk").parameter_changes == () and load_scenario("walk").supervisor


@pytest.mark.parametrize("item, field", [
    ("{t_s: -1, node: /tfs_pattern_gen, name: R_I, value: 1}", "parameter_changes[0].t_s"),
    ("{t_s: 1, node: /nope, name: R_I, value: 1}", "parameter_changes[0].node"),
    ("{t_s: 1, node: /tfs_pattern_gen, name: R_I}", "parameter_changes[0]"),
    ("{t_s: 1, node: /tfs_pattern_gen, name: R_I, value: fast}", "parameter_changes[0].value"),
])
def test_scenario_bad_parameter_changes(tmp_path, item, field):
    with pytest.raises(ConfigError) as err:
        load_scenario(_write(tmp_path, f"parameter_changes:\n  - {item}\n"))
    assert err.value.field == field


def test_shipped_scenarios_load():
    for name in ("frequency_sweep_fig51", "step_length_523", "undulating_1", "undulating_2", "undulating_3"):
        assert load_scenario(name).parameter_changes is not None


# --- one short in-process run ------------------------------------------------------------------

def test_short_run_with_frequency_and_scale_changes(x_sym):
    from mujoco_bridge.core.scenario import ParameterChange

    robot = load_robot("nusbip")
    sup = make_supervisor(robot, x_sym)
    changes = [ParameterChange(1.5, "/tfs_pattern_gen", "omega_h_rad_s", 4.8),
               ParameterChange(2.5, "/tfs_supervisor", "step_scale", 1.1)]
    res = run_episode(robot, parse_terrain("flat"), x_sym, 0.8, 5.0, supervisor=sup, parameter_changes=changes)
    assert not res.fell and res.touchdowns >= 6
    names = [(src, k) for _, src, k, _ in res.applied_changes]
    assert ("scenario", "omega_h_rad_s") in names and ("supervisor@midstance", "R_I") in names
    assert min(res.touchdown_step_lengths_m[1:]) > 0.2


def test_slope_regression_never_asks_for_a_knee_beyond_straight():
    rng = SlopeRange(2, 15, (0, 0, 0.0, -0.03), (0, 0, 0.02, -0.1))  # c_k < 0 below 5 degrees
    assert rng.evaluate(3.0) == (pytest.approx(-0.03), 0.0)
    assert rng.evaluate(10.0)[1] == pytest.approx(0.1)

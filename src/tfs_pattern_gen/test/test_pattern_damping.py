"""Strategy 2's frontal reference (thesis 7.1, eqs 7.1-7.3) in a 3D pattern file:
``frontal: {damping: {R_y, phi, k_d}}``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mujoco_bridge.core.errors import ConfigError
from tfs_pattern_gen.core.frontal import DampingPattern
from tfs_pattern_gen.core.pattern_file import load_pattern, pattern_from_dict, save_pattern


def _hoap1_basic_with(damping: Any) -> dict[str, Any]:
    pf = load_pattern("hoap1_basic")
    assert pf.frontal is not None and pf.frontal.halves is not None
    c1, r1, c2 = pf.frontal.halves
    return {"name": "d", "omega_h_rad_s": pf.pattern.omega_h_rad_s,
            "chromosome": [float(v) for v in (*pf.frontal.d, *pf.pattern.chromosome)],
            "frontal": {"c1": c1, "R1": r1, "c2": c2, "damping": damping}}


def test_a_damping_pattern_file_loads_back_as_written(tmp_path: Path) -> None:
    path = tmp_path / "d.yaml"
    save_pattern(path, _hoap1_basic_with({"R_y": 0.035, "phi": -0.01, "k_d": 12.5}))
    pf = load_pattern(path)
    assert pf.is_3d and pf.frontal is not None
    assert pf.frontal.damping == DampingPattern(0.035, -0.01, 12.5)
    assert pf.frontal.halves is not None  # the hip-roll reference is kept beside it
    assert pattern_from_dict(_hoap1_basic_with({"R_y": 0.03, "k_d": 2.0}), "p.yaml").frontal.damping == \
        DampingPattern(0.03, 0.0, 2.0)  # phi defaults to 0
    assert load_pattern("hoap1_basic").frontal.damping is None  # type: ignore[union-attr]


@pytest.mark.parametrize(("damping", "field"), [
    ({"R_y": 0.035, "k_d": 0.0}, "frontal.damping.k_d"),
    ({"R_y": 0.035, "k_d": -3.0}, "frontal.damping.k_d"),
    ({"R_y": -0.01, "k_d": 3.0}, "frontal.damping.R_y"),
    ({"R_y": 0.6, "k_d": 3.0}, "frontal.damping.R_y"),
    ({"R_y": 0.035, "k_d": 3.0, "phi": "x"}, "frontal.damping.phi"),
    ({"R_y": 0.035, "k_d": 3.0, "phi": 2.0}, "frontal.damping.phi"),
    ({"R_y": 0.035, "k_d": math.inf}, "frontal.damping.k_d"),
    ({"k_d": 3.0}, "frontal.damping.R_y"),
    ({"R_y": 0.035}, "frontal.damping.k_d"),
    ({"R_y": 0.035, "k_d": 3.0, "omega": 7.0}, "frontal.damping.omega"),
    ({"R_y": 0.035, "k_d": 3.0, "k_p": -1.0}, "frontal.damping.k_p"),
    ({"R_y": 0.035, "k_d": 3.0, "k_p": math.nan}, "frontal.damping.k_p"),
    ({"R_y": 0.035, "k_d": 3.0, "k_p": math.inf}, "frontal.damping.k_p"),
    ({"R_y": 0.035, "k_d": 3.0, "k_p": "x"}, "frontal.damping.k_p"),
    ([0.035, 3.0], "frontal.damping"),
])
def test_a_bad_damping_field_is_a_one_line_error_naming_it(damping: Any, field: str) -> None:
    with pytest.raises(ConfigError) as err:
        pattern_from_dict(_hoap1_basic_with(damping), "p.yaml")
    assert err.value.field == field
    assert "\n" not in str(err.value) and field in str(err.value)


phis = st.floats(-0.5, 0.5)


@settings(max_examples=100, deadline=None)
@given(st.floats(0.0, 0.2), phis, st.floats(0.1, 100.0), st.floats(0.0, 1.0), st.floats(1.0, 10.0),
       st.floats(-1.0, 1.0).filter(lambda v: abs(v) > 1e-6))
def test_the_damping_torque_vanishes_on_the_reference_velocity_and_pushes_toward_it(
        r_y: float, phi: float, k_d: float, t: float, omega: float, dv: float) -> None:
    p = DampingPattern(r_y, phi, k_d)
    v_hat = p.velocity_at(t, omega)
    assert math.isclose(v_hat, r_y * omega * math.cos(omega * t) + phi, abs_tol=1e-12)  # eq 7.2
    assert math.isclose(p.position_at(t, omega), r_y * math.sin(omega * t) + phi * t, abs_tol=1e-12)  # eq 7.1
    assert p.torque(v_hat, v_hat) == 0.0  # eq 7.3: no torque when the velocities match
    tau = p.torque(v_hat, v_hat - dv)  # slower than the reference: a push along +y (stance sense)
    assert math.isclose(tau, k_d * dv, rel_tol=1e-9, abs_tol=1e-9)
    assert (tau > 0) == (dv > 0)


def test_with_phi_changes_phi_only_and_the_bounds_hold() -> None:
    p = DampingPattern(0.035, 0.0, 12.0)
    q = p.with_phi(0.02)
    assert (q.r_y_m, q.phi_m_s, q.k_d_nm_s_m) == (0.035, 0.02, 12.0) and p.phi_m_s == 0.0
    # phi shifts the reference velocity uniformly, and the position by phi t (eqs 7.1, 7.2)
    assert math.isclose(q.velocity_at(0.2, 7.0) - p.velocity_at(0.2, 7.0), 0.02)
    assert math.isclose(q.position_at(0.2, 7.0) - p.position_at(0.2, 7.0), 0.004)
    for bad in ((0.035, 0.0, 0.0), (-0.1, 0.0, 1.0), (0.035, math.nan, 1.0)):
        with pytest.raises(ValueError):
            DampingPattern(*bad)


def test_k_p_defaults_to_the_thesis_zero_and_loads_from_the_file() -> None:
    assert DampingPattern(0.035, 0.0, 12.0).k_p_nm_m == 0.0
    assert load_pattern("nusbip3d_damping").frontal.damping.k_p_nm_m == 0.0  # type: ignore[union-attr]
    pf = pattern_from_dict(_hoap1_basic_with({"R_y": 0.03, "k_d": 2.0, "k_p": 40.0}), "p.yaml")
    assert pf.frontal is not None and pf.frontal.damping == DampingPattern(0.03, 0.0, 2.0, 40.0)
    assert pf.frontal.damping.with_phi(0.01).k_p_nm_m == 40.0  # a learner's phi keeps k_p
    kp = load_pattern("nusbip3d_damping_kp").frontal.damping  # type: ignore[union-attr]
    assert kp is not None and kp.k_p_nm_m > 0.0
    for bad in (-1.0, math.nan, math.inf):
        with pytest.raises(ValueError):
            DampingPattern(0.035, 0.0, 1.0, bad)


@settings(max_examples=100, deadline=None)
@given(st.floats(0.0, 0.2), phis, st.floats(0.1, 100.0), st.floats(0.0, 5000.0), st.floats(0.0, 1.0),
       st.floats(1.0, 10.0), st.floats(0.05, 0.3), st.floats(-0.1, 0.1))
def test_the_spring_pushes_the_com_back_to_eq_7_1_from_the_symmetric_touch_down(
        r_y: float, phi: float, k_d: float, k_p: float, t: float, omega: float, s: float, dy: float) -> None:
    p = DampingPattern(r_y, phi, k_d, k_p)
    y_hat = p.position_reference(t, omega, s)
    period = math.pi / omega
    y_0 = -0.5 * (s + phi * period)
    assert math.isclose(y_hat, y_0 + r_y * math.sin(omega * t) + phi * t, abs_tol=1e-12)  # eq 7.1
    # symmetric: the end of a step, seen from the new ankle (s inward, sense reversed), is y_0 again
    y_end = p.position_reference(period, omega, s)
    assert math.isclose(-(s + y_end), p.position_reference(0.0, omega, s), abs_tol=1e-9)
    v_hat = p.velocity_at(t, omega)
    # eq 7.3 with its spring: k_p (y_hat - y) + k_d (y_dot_hat - y_dot)
    assert math.isclose(p.torque(v_hat, v_hat, y_hat, y_hat - dy), k_p * dy, rel_tol=1e-9, abs_tol=1e-9)
    assert p.torque(v_hat, v_hat, y_hat, y_hat) == 0.0
    assert DampingPattern(r_y, phi, k_d).torque(v_hat, v_hat, y_hat, y_hat - dy) == 0.0  # k_p = 0: eq 7.3 as printed

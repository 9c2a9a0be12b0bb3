"""Frontal formulations (eqs 6.8, 6.10-6.11, 7.1-7.3): defining properties."""

from __future__ import annotations

import numpy as np
import pytest

from tfs_pattern_gen.core.frontal import (
    DampingPattern,
    continuity_gap_6_10,
    lateral_tfs_6_8,
    lateral_tfs_6_10,
    lateral_tfs_6_11,
    r1_for_continuity,
)

T = 0.72


def test_6_8_starts_and_ends_at_offset_and_scales() -> None:
    d = [0.2298, -0.0002, -0.0042, 0.0003, 0.0001]  # x_HOAP, eq 6.9
    v = lateral_tfs_6_8(np.array([0.0, T]), d, T, r=1.0, c=0.01)
    assert np.allclose(v, 0.01)
    t = np.linspace(0, T, 11)
    assert np.allclose(lateral_tfs_6_8(t, d, T, r=2.0), 2 * lateral_tfs_6_8(t, d, T, r=1.0))
    assert lateral_tfs_6_8(T / 2, [0.2], T) == pytest.approx(0.2)


def test_6_11_continuous_with_r1_rule() -> None:
    d1, c1, c2, r2 = 0.22, 0.15, 0.003, 1.0
    r1 = r1_for_continuity(d1, c1, c2, r2)
    assert c1 + r1 * d1 == pytest.approx(c2 + r2 * d1)
    eps = 1e-9
    v = lateral_tfs_6_11(np.array([0.0, T / 2 - eps, T / 2 + eps, T]), T, d1, c1, r1, c2, r2)
    assert v[0] == pytest.approx(c1)
    assert v[1] == pytest.approx(v[2], abs=1e-7)
    assert v[3] == pytest.approx(c2)
    # the join is the peak: slope zero from both sides
    h = 1e-5
    left = lateral_tfs_6_11(np.array([T / 2 - h, T / 2]), T, d1, c1, r1, c2, r2)
    right = lateral_tfs_6_11(np.array([T / 2, T / 2 + h]), T, d1, c1, r1, c2, r2)
    assert abs(np.diff(left)[0]) / h < 1e-3 and abs(np.diff(right)[0]) / h < 1e-3


def test_6_10_gap_and_endpoints() -> None:
    d1, d2, tm = [0.2, 0.01], [0.18, -0.02], 0.3
    c1, c2, r2 = 0.05, 0.0, 1.0
    r1 = 1.0
    gap = continuity_gap_6_10(d1, d2, c1, r1, c2, r2)
    c1 += gap  # shift c1 so the two pieces meet
    assert continuity_gap_6_10(d1, d2, c1, r1, c2, r2) == pytest.approx(0.0, abs=1e-12)
    v = lateral_tfs_6_10(np.array([0.0, tm - 1e-9, tm + 1e-9, T]), T, tm, d1, d2, c1, r1, c2, r2)
    assert v[0] == pytest.approx(c1) and v[3] == pytest.approx(c2)
    assert v[1] == pytest.approx(v[2], abs=1e-7)


def test_7_1_7_2_derivative_and_phi_drift() -> None:
    ry, w, phi = 0.03, np.pi / T, 0.02
    p = DampingPattern(ry, phi, 20.0)
    t = np.linspace(0.01, T - 0.01, 50)
    h = 1e-6
    fd = np.array([(p.position_at(ti + h, w) - p.position_at(ti - h, w)) / (2 * h) for ti in t])
    assert np.allclose([p.velocity_at(ti, w) for ti in t], fd, atol=1e-6)
    # phi is the mean lateral velocity over a step: the body ends phi*T from where it started.
    assert p.position_at(T, w) - p.position_at(0.0, w) == pytest.approx(phi * T)
    assert p.torque(0.1, 0.05) == pytest.approx(1.0)


def test_6_10_sums_every_order() -> None:
    # eq 6.10: sum over i = 1 .. 2k + 1, even orders included (sin(2 w1 t) with w1 = pi / (2 Tm)).
    d1, tm = [0.2, 0.05, 0.01], 0.3
    t = tm / 2
    w1 = np.pi / (2 * tm)
    expected = 0.02 + 1.0 * sum(d * np.sin((i + 1) * w1 * t) for i, d in enumerate(d1))
    v = lateral_tfs_6_10(np.array([t]), T, tm, d1, [0.2], 0.02, 1.0, 0.0, 1.0)
    assert v[0] == pytest.approx(expected)
    assert v[0] != pytest.approx(0.02 + 0.2 * np.sin(w1 * t) + 0.01 * np.sin(3 * w1 * t))

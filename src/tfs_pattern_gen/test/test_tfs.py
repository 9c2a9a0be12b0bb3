"""TFS core (eqs 3.5-3.11): the reading-notes x_sym check, derivatives, continuity, online changes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tfs_pattern_gen.core.tfs import (
    I_T1,
    I_T2,
    JOINT_NAMES,
    LEFT,
    RIGHT,
    TfsClock,
    TfsPattern,
    foot_position,
    sagittal_trajectories,
)

# eq 4.5 (reading-notes section 2)
X_SYM = np.array([0.277, -0.087, 0.022, -0.008, -0.000, -0.397, -0.118, -0.024, -0.017, -0.006,
                  0.457, 0.200, -0.038, -0.077, -0.046, -0.036, 0.000, 0.050, 0.440])
OMEGA = 4.36
L1 = L2 = 0.3


def _feet(q):
    lx, lz = foot_position(q[..., 0, :], q[..., 1, :], L1, L2)
    rx, rz = foot_position(q[..., 3, :], q[..., 4, :], L1, L2)
    return lx, lz, rx, rz


def test_x_sym_reading_notes_check() -> None:
    q = TfsPattern(X_SYM, OMEGA).at_time([0.44]).q
    lx, lz, rx, rz = _feet(q)
    assert abs(lz[0] - rz[0]) < 1e-3  # equal foot heights at t2 (0.25 mm)
    assert rx[0] - lx[0] == pytest.approx(0.301, abs=1e-3)  # step length
    assert q[JOINT_NAMES.index("right_knee"), 0] == pytest.approx(0.180, abs=5e-4)  # swing knee
    assert q[JOINT_NAMES.index("left_knee"), 0] == pytest.approx(0.0, abs=1e-9)  # stance knee
    # Largest swing-foot clearance over the left-support step [t2 - Ts, t2): 42 mm at t0.
    ts = np.pi / OMEGA
    t = np.linspace(0.44 - ts, 0.44, 4001)
    lx, lz, rx, rz = _feet(TfsPattern(X_SYM, OMEGA).at_time(t).q)
    clearance = rz - lz
    i = int(np.argmax(clearance))
    assert clearance[i] == pytest.approx(0.042, abs=5e-4)
    assert abs(t[i]) < 2e-3


def test_phases_and_support() -> None:
    ts = np.pi / OMEGA
    t = np.array([0.0, 0.43, 0.45, ts + 0.43, ts + 0.45])
    j = TfsPattern(X_SYM, OMEGA).at_time(t)
    assert list(j.support[:]) == [LEFT, LEFT, RIGHT, RIGHT, LEFT]
    assert np.allclose(j.phase, t / (2 * ts))


def _fd_check(x: np.ndarray, omega: float, r1: float, r2: float, slope: float) -> None:
    ts = np.pi / omega
    t = np.linspace(0.0, 2 * ts, 3001)[:-1]
    h = 1e-6
    j0 = sagittal_trajectories(x, omega, t, r1, r2, slope)
    jp = sagittal_trajectories(x, omega, t + h, r1, r2, slope)
    jm = sagittal_trajectories(x, omega, t - h, r1, r2, slope)
    # Away from the phase switches (where the pieces change), derivatives are smooth.
    switches = np.array([0.0, x[I_T1], x[I_T2], ts, x[I_T1] + ts, x[I_T2] + ts, 2 * ts])
    ok = np.min(np.abs(t[:, None] - switches[None, :]), axis=1) > 1e-4
    vel_fd = (jp.q - jm.q) / (2 * h)
    acc_fd = (jp.qd - jm.qd) / (2 * h)
    assert np.allclose(j0.qd[:, ok], vel_fd[:, ok], atol=1e-5)
    assert np.allclose(j0.qdd[:, ok], acc_fd[:, ok], atol=1e-4)


@settings(max_examples=25, deadline=None)
@given(
    coef=st.lists(st.floats(-0.5, 0.5), min_size=15, max_size=15),
    ch=st.floats(-0.3, 0.3),
    ck=st.floats(0.0, 0.3),
    f1=st.floats(0.0, 0.3),
    f2=st.floats(0.35, 0.95),
    omega=st.floats(2.0, 8.0),
    r1=st.floats(0.5, 1.5),
    r2=st.floats(0.5, 1.5),
    slope=st.floats(-0.3, 0.3),
)
def test_derivatives_match_finite_differences(coef, ch, ck, f1, f2, omega, r1, r2, slope) -> None:
    ts = np.pi / omega
    x = np.array([*coef, ch, ck, f1 * ts, f2 * ts])
    _fd_check(x, omega, r1, r2, slope)


def test_x_sym_derivatives_match_finite_differences() -> None:
    _fd_check(X_SYM, OMEGA, 1.0, 1.0, 0.0)


@settings(max_examples=20, deadline=None)
@given(omega=st.floats(3.0, 5.1), eps=st.floats(1e-9, 1e-7))
def test_x_sym_continuous_across_phase_boundaries(omega: float, eps: float) -> None:
    pat = TfsPattern(X_SYM, OMEGA).with_changes(omega_h_rad_s=omega)
    x = pat.effective_chromosome()
    ts = np.pi / omega
    bounds = np.array([x[I_T1], x[I_T2], ts, x[I_T1] + ts, x[I_T2] + ts, 2 * ts])
    before = pat.at_time(bounds - eps).q
    after = pat.at_time(bounds + eps).q
    # |dq/dt| < 10 rad/s, so a true jump would exceed this bound by orders of magnitude.
    assert np.max(np.abs(after - before)) < 1e-5


def test_swing_ankle_keeps_sole_parallel() -> None:
    j = TfsPattern(X_SYM, OMEGA).at_time(np.linspace(0, 1.4, 50), slope_rad=0.17)
    q = j.q
    for hip, knee, ankle in ((0, 1, 2), (3, 4, 5)):
        assert np.allclose(q[hip] + q[knee] + q[ankle], -0.17)  # foot pitch (toe-down +) = -slope


def test_online_change_keeps_phase() -> None:
    clock = TfsClock(TfsPattern(X_SYM, OMEGA))
    clock.advance(0.3)
    phase = clock.phase
    support_before = clock.sample().support.copy()
    q_before = clock.sample().q.copy()
    clock.change(omega_h_rad_s=5.0)
    assert clock.phase == phase
    assert np.array_equal(clock.sample().support, support_before)
    assert np.allclose(clock.sample().q, q_before)  # omega change alone: positions continuous
    x = clock.pattern.effective_chromosome()
    assert x[I_T2] / (np.pi / 5.0) == pytest.approx(0.44 / (np.pi / OMEGA))  # t2 kept as fraction of Ts
    clock.change(R_I=0.8, R_II=0.8, c_h=0.0)
    assert clock.phase == phase
    clock.advance(0.1)
    assert clock.phase == pytest.approx(phase + 0.1 * 5.0 / (2 * np.pi))
    with pytest.raises(ValueError):
        clock.change(t2=0.3)


def test_r_by_phase() -> None:
    # R_I scales the support leg, R_II the swing leg.
    t = np.array([0.2])  # left support, right swing
    base = TfsPattern(X_SYM, OMEGA).at_time(t).q
    scaled = TfsPattern(X_SYM, OMEGA, R_I=0.5, R_II=1.0).at_time(t).q
    ch = X_SYM[15]
    assert np.allclose(scaled[3:5], base[3:5])  # right (swing) unchanged
    assert scaled[0, 0] - ch == pytest.approx(0.5 * (base[0, 0] - ch))


def test_population_vectorised() -> None:
    xs = np.stack([X_SYM, X_SYM * np.r_[np.ones(15) * 0.9, 1, 1, 1, 1]])
    t = np.linspace(0, 1.4, 40)
    j = sagittal_trajectories(xs, OMEGA, t)
    assert j.q.shape == (2, 6, 40)
    assert np.allclose(j.q[0], sagittal_trajectories(X_SYM, OMEGA, t).q)


def test_invalid_pattern() -> None:
    with pytest.raises(ValueError):
        TfsPattern(X_SYM[:5], OMEGA)
    bad = X_SYM.copy()
    bad[I_T1] = 0.5
    with pytest.raises(ValueError):
        TfsPattern(bad, OMEGA)


@pytest.mark.parametrize("gene", [0, 7, 14, 15, 16])
@pytest.mark.parametrize("value", [3.2, -1e9, 1e308])
def test_a_term_beyond_half_a_turn_is_refused(gene: int, value: float) -> None:
    bad = X_SYM.copy()
    bad[gene] = value
    with pytest.raises(ValueError, match=f"x{gene}"):
        TfsPattern(bad, OMEGA)

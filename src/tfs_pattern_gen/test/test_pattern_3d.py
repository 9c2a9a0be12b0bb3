"""3D pattern files and the /tfs_pattern array with its hip-roll part (eqs 6.8, 6.9, 6.11)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mujoco_bridge.core.errors import ConfigError
from tfs_pattern_gen.core.frontal import DampingPattern, FrontalPattern, r1_for_continuity
from tfs_pattern_gen.core.pattern_file import load_pattern, pattern_from_dict
from tfs_pattern_gen.core.pattern_msg import FIELDS, frontal_from_array, pattern_from_array, pattern_to_array


def test_x_hoap_holds_eq_6_9_in_its_order() -> None:
    pf = load_pattern("x_hoap")
    assert pf.is_3d and pf.frontal is not None
    assert pf.frontal.d == (0.2298, -0.0002, -0.0042, 0.0003, 0.0001)
    assert np.isclose(pf.pattern.chromosome[0], 0.2336) and np.isclose(pf.pattern.chromosome[-1], 0.430)


def test_the_basic_frontal_pattern_is_continuous_and_ends_at_c2() -> None:
    f = load_pattern("x_hoap_basic").frontal
    assert f is not None and f.halves == (0.15, 0.675, 0.003)
    period = math.pi / 3.2
    q, _ = f.sample(np.array([0.0, 0.5 * period - 1e-9, 0.5 * period + 1e-9, period]), period)
    assert np.isclose(q[0], 0.15) and np.isclose(q[1], q[2], atol=1e-6) and np.isclose(q[3], 0.003)


@pytest.mark.parametrize("frontal", [FrontalPattern((0.2, 0.01, 0.0, 0.0, -0.001), 0.9, 0.02),
                                     FrontalPattern((0.22, 0, 0, 0, 0), 1.0, 0.0, (0.15, 0.675, 0.003)),
                                     FrontalPattern((0.22, 0, 0, 0, 0), 1.0, 0.0, None,
                                                    DampingPattern(0.012, -0.013, 20.0)),
                                     FrontalPattern((0.22, 0, 0, 0, 0), 1.0, 0.0, None,
                                                    DampingPattern(0.04, -0.005, 160.0, 650.0))])
def test_a_3d_pattern_survives_the_message(frontal: FrontalPattern) -> None:
    pf = load_pattern("x_hoap")
    data = pattern_to_array(pf.pattern, 0.0, frontal)
    assert len(data) > len(FIELDS)
    pattern, _ = pattern_from_array(data)
    assert np.allclose(pattern.chromosome, pf.pattern.chromosome)
    assert frontal_from_array(data) == frontal
    assert frontal_from_array(pattern_to_array(pf.pattern)) is None


def test_a_frontal_part_on_a_planar_pattern_and_half_a_two_half_form_are_refused() -> None:
    planar = load_pattern("x_sym")
    base = {"omega_h_rad_s": 4.36, "chromosome": [float(v) for v in planar.pattern.chromosome]}
    with pytest.raises(ConfigError, match="frontal"):
        pattern_from_dict({**base, "frontal": {"R": 1.0}}, "p.yaml")
    genes = [0.2, 0, 0, 0, 0, *base["chromosome"]]
    with pytest.raises(ConfigError) as err:
        pattern_from_dict({**base, "chromosome": genes, "frontal": {"c1": 0.1, "R1": 0.5}}, "p.yaml")
    assert err.value.field == "frontal.c2"
    with pytest.raises(ValueError, match="planar"):
        load_pattern("x_hoap").check_robot("nusbip", False)


def test_a_damping_flag_or_phi_out_of_bounds_in_the_message_is_refused() -> None:
    pf = load_pattern("x_hoap")
    data = pattern_to_array(pf.pattern, 0.0, FrontalPattern((0.22,), damping=DampingPattern(0.012, 0.0, 20.0)))
    bad_flag, bad_phi = list(data), list(data)
    bad_flag[len(FIELDS) + 11] = 0.5
    bad_phi[len(FIELDS) + 13] = 5.0
    with pytest.raises(ValueError, match="damping must be 0 or 1"):
        frontal_from_array(bad_flag)
    with pytest.raises(ValueError, match="phi"):
        frontal_from_array(bad_phi)
    bad_kp = list(data)
    bad_kp[len(FIELDS) + 15] = -1.0  # eq 7.3's spring k_p (beyond the thesis): never negative
    with pytest.raises(ValueError, match="k_p"):
        frontal_from_array(bad_kp)


def test_with_c1_moves_the_first_half_only_and_keeps_it_continuous() -> None:
    f = FrontalPattern((0.22, 0, 0, 0, 0), 1.0, 0.0, (0.15, 0.675, 0.003))
    moved = f.with_c1(0.13)
    assert moved.halves is not None and moved.halves[0] == 0.13 and moved.halves[2] == 0.003
    assert moved.r2 == pytest.approx(f.r2) and moved.halves[1] == r1_for_continuity(0.22, 0.13, 0.003, f.r2)
    period = 0.7
    q, _ = moved.sample(np.array([0.5 * period - 1e-9, 0.5 * period + 1e-9]), period)
    assert np.isclose(q[0], q[1], atol=1e-6)
    with pytest.raises(ValueError, match="two-half"):
        FrontalPattern((0.22,)).with_c1(0.1)

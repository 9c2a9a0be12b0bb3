"""Fuzzed set_parameters on a 3D pattern's /tfs_pattern_gen, in-process (issues 14, 16).

The frontal parameters: eq 6.8's R and c, eq 6.11's c1 (the balance agent's, strategy 1) and
the damping reference's phi (strategy 2), which a pattern without that form refuses. Whatever
is accepted, the published frontal reference decodes and holds the accepted values.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import pytest
import rclpy
from fuzz_support import FUZZ, check_set, param_changes, running_node
from hypothesis import given
from hypothesis import strategies as st

from tfs_pattern_gen.core.pattern_msg import frontal_from_array, pattern_to_array
from tfs_pattern_gen.pattern_gen_node import FRONTAL_PARAM_NAMES, PatternGenNode
from tfs_pattern_gen.pattern_gen_params import BALANCE_PARAMS, ONLINE_PARAMS

SPECS = {s.name: s for s in (*ONLINE_PARAMS, *BALANCE_PARAMS)}


@pytest.fixture(scope="module")
def node() -> Iterator[PatternGenNode]:
    yield from running_node(PatternGenNode, ["--ros-args", "-p", "pattern:=hoap1_c1_shifted"])


def rule(name: str, value: Any) -> str | None:
    if name == "frontal_phi_m_s":
        return "no damping reference"  # hoap1_c1_shifted has eq 6.11's halves, no damping
    return SPECS[name].check(value) if name in SPECS else None


@FUZZ
@given(changes=param_changes([*FRONTAL_PARAM_NAMES, "omega_h_rad_s"]), atomically=st.booleans())
def test_frontal_parameters_survive_hostile_values(node: PatternGenNode, changes: list[tuple[str, Any]],
                                                   atomically: bool) -> None:
    check_set(node, changes, atomically, rule)
    frontal = node.frontal_pattern()
    assert frontal is not None and frontal.halves is not None and frontal.damping is None
    decoded = frontal_from_array(pattern_to_array(node.pattern, node.slope_rad, frontal))
    assert decoded == frontal and all(math.isfinite(v) for v in decoded.halves or ())
    assert frontal.halves[0] == node.get_parameter("frontal_c1_rad").value
    assert frontal.r == node.get_parameter("frontal_r").value
    node.publish()


def test_phi_on_a_pattern_without_damping_is_refused_with_why(node: PatternGenNode) -> None:
    result = node.set_parameters([rclpy.parameter.Parameter("frontal_phi_m_s", value=0.01)])[0]
    assert not result.successful and "no damping reference" in result.reason


def test_another_basic_pattern_takes_over_with_the_values_sent_beside_it(node: PatternGenNode) -> None:
    # Variable-speed walking (thesis 6.4): /tfs_balance_agent sends the next basic pattern and its
    # file's online values in one call; a planar or missing file is refused and nothing changes.
    from rclpy.parameter import Parameter

    from tfs_pattern_gen.core.pattern_file import load_pattern, online_values

    before = (node.pattern, node.frontal_pattern())
    for bad, why in (("x_sym", "x_sym is not 3D"), ("no_such_pattern", "basic_pattern:")):
        result = node.set_parameters([Parameter("basic_pattern", value=bad)])[0]
        assert not result.successful and why in result.reason
        assert (node.pattern, node.frontal_pattern()) == before
    slow = load_pattern("hoap1_c1_slow")
    values = online_values(slow) | {"frontal_c1_rad": slow.frontal.halves[0] + 0.01}
    result = node.set_parameters_atomically([Parameter("basic_pattern", value="hoap1_c1_slow"),
                                             *(Parameter(k, value=float(v)) for k, v in values.items())])
    assert result.successful, result.reason
    assert node.pattern.omega_h_rad_s == slow.pattern.omega_h_rad_s
    assert list(node.pattern.effective_chromosome()) == list(slow.pattern.effective_chromosome())
    assert node.frontal_pattern() == slow.frontal.with_c1(slow.frontal.halves[0] + 0.01)
    node.set_parameters([Parameter("basic_pattern", value="hoap1_c1_shifted")])  # back, for the other tests
    assert node.pattern.omega_h_rad_s == slow.pattern.omega_h_rad_s  # the online values are kept

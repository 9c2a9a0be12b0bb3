"""Fuzzed set_parameters on /tfs_pattern_gen, in-process (issue 16).

``node.set_parameters`` runs the descriptor checks and on-set callback that the
node's ``~/set_parameters`` service runs. An accepted change is published as a
pattern the controller can play (finite, decodable); a refusal carries a reason
and keeps the old value and the old pattern.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import pytest
from fuzz_support import FUZZ, check_set, param_changes, running_node
from hypothesis import given
from hypothesis import strategies as st

from tfs_pattern_gen.core.pattern_msg import pattern_from_array, pattern_to_array
from tfs_pattern_gen.pattern_gen_node import PatternGenNode
from tfs_pattern_gen.pattern_gen_params import ONLINE_PARAMS, PATTERN_FILE_PARAMS, SLOPE_PARAM

SPECS = {s.name: s for s in (*PATTERN_FILE_PARAMS, *ONLINE_PARAMS, SLOPE_PARAM)}


@pytest.fixture(scope="module")
def node() -> Iterator[PatternGenNode]:
    yield from running_node(PatternGenNode, [])


@FUZZ
@given(changes=param_changes([*SPECS, "use_sim_time"]), atomically=st.booleans())
def test_pattern_gen_parameters_survive_hostile_values(node: PatternGenNode, changes: list[tuple[str, Any]],
                                                       atomically: bool) -> None:
    before = pattern_to_array(node.pattern, node.slope_rad)
    published = node.changes
    accepted = check_set(node, changes, atomically,
                         lambda name, value: SPECS[name].check(value) if name in SPECS else None)
    after = pattern_to_array(node.pattern, node.slope_rad)
    assert all(math.isfinite(v) for v in after)
    pattern_from_array(after)  # what /tfs_pattern carries decodes on the controller's side
    if not any(accepted):
        assert after == before and node.changes == published
    assert node.slope_rad == node.get_parameter("slope_rad").value
    assert node.pattern.omega_h_rad_s == node.get_parameter("omega_h_rad_s").value
    node.publish()

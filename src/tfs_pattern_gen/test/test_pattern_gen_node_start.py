"""/tfs_pattern_gen starts with the gait its pattern file walks in process: the file's step scale,
stride frequency and posture overrides (c_h, c_k chosen by walking), not the chromosome's planned
posture genes."""

from __future__ import annotations

import numpy as np
import pytest
from fuzz_support import running_node

from tfs_pattern_gen.core.pattern_file import load_pattern
from tfs_pattern_gen.pattern_gen_node import PatternGenNode


@pytest.mark.parametrize("name", ["x_sym_up10", "slope_up10", "x_sym_fast"])
def test_the_node_plays_the_file_as_in_process(name: str) -> None:
    pf = load_pattern(name)
    for node in running_node(PatternGenNode, ["--ros-args", "-p", f"pattern:={name}"]):
        assert node.get_parameter("c_h_rad").value == pf.pattern.c_h
        assert node.get_parameter("c_k_rad").value == pf.pattern.c_k
        assert node.get_parameter("R_I").value == pf.pattern.R_I
        assert node.get_parameter("omega_h_rad_s").value == pf.pattern.omega_h_rad_s
        assert node.slope_rad == pf.slope_rad
        phases = np.linspace(0.0, 1.0, 40, endpoint=False)
        for a, b in zip(node.pattern.at_phase(phases), pf.pattern.at_phase(phases), strict=True):
            np.testing.assert_array_equal(a, b)

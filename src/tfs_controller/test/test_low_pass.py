"""The first-order low-pass the push readers share."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from tfs_controller.core.low_pass import LowPass


def test_a_step_reaches_63_percent_after_one_time_constant() -> None:
    f = LowPass(0.08)
    for _ in range(80):
        f.update(10.0, 0.001)
    assert math.isclose(f.value, 10.0 * (1.0 - math.exp(-1.0)), rel_tol=0.01)


def test_no_time_constant_or_a_long_sample_passes_the_input_through() -> None:
    assert LowPass(0.0).update(7.5, 0.001) == 7.5
    assert LowPass(0.01).update(-3.0, 0.5) == -3.0


@given(st.lists(st.floats(-100.0, 100.0), min_size=1, max_size=50), st.floats(0.001, 1.0))
def test_the_output_stays_within_the_inputs_seen(xs: list[float], tau_s: float) -> None:
    f = LowPass(tau_s)
    lo, hi = min(0.0, *xs), max(0.0, *xs)
    for x in xs:
        assert lo - 1e-9 <= f.update(x, 0.001) <= hi + 1e-9

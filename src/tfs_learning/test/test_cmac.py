"""CMAC (thesis 3.3.2): addressing, eq 3.42 output, eq 3.43 update, generalisation width."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from tfs_learning.core.cmac import Cmac, CmacConfig


def test_one_layer_is_a_lookup_table() -> None:
    cmac = Cmac(CmacConfig(widths=(0.1,), layers=1, table_size=1024, alpha=1.0))
    cmac.update([[0.05]], 2.0)
    assert cmac.predict([[0.01]])[0] == pytest.approx(2.0)  # same cell
    assert cmac.predict([[0.099]])[0] == pytest.approx(2.0)
    assert cmac.predict([[0.101]])[0] == pytest.approx(0.0)  # next cell: untouched
    assert cmac.predict([[-0.001]])[0] == pytest.approx(0.0)


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-5, 5), y0=st.floats(-10, 10), target=st.floats(-10, 10), alpha=st.floats(0.01, 1.0))
def test_an_update_moves_the_output_toward_its_target_by_alpha(x: float, y0: float, target: float,
                                                               alpha: float) -> None:
    cmac = Cmac(CmacConfig(widths=(0.3, 0.5), layers=16, table_size=1 << 14, alpha=alpha, initial_output=y0))
    assume(np.unique(cmac.indices([[x, -x]])).size == 16)  # no hash collision within the input
    before = cmac.predict([[x, -x]])[0]
    assert before == pytest.approx(y0)
    cmac.update([[x, -x]], target)
    after = cmac.predict([[x, -x]])[0]
    assert after - before == pytest.approx(alpha * (target - before), abs=1e-9)  # eq 3.43 summed over C


def test_generalisation_ends_one_field_width_away() -> None:
    width = 0.2
    cmac = Cmac(CmacConfig(widths=(width, 1.0), layers=32, table_size=1 << 16, alpha=0.5))
    cmac.update([[1.0, 0.0]], 1.0)
    near = cmac.predict(np.array([[1.0 + d, 0.0] for d in (0.0, 0.05, 0.1, 0.15)]))
    assert np.all(near > 0) and np.all(np.diff(near) <= 0) and near[-1] < near[0]  # falls off with distance
    far = cmac.predict(np.array([[1.0 + d, 0.0] for d in (width, 0.25, -width, 1.0)]))
    assert np.allclose(far, 0.0)


def test_deterministic_and_vectorised() -> None:
    cfg = CmacConfig(widths=(0.1, 0.2, 0.3), layers=8, table_size=4096, alpha=0.3)
    rng = np.random.default_rng(0)
    xs, ys = rng.uniform(-1, 1, (50, 3)), rng.uniform(-1, 1, 50)
    a, b = Cmac(cfg), Cmac(cfg)
    a.update(xs, ys)
    for x, y in zip(xs, ys, strict=True):
        b.update(x, y)
    assert np.array_equal(a.weights, b.weights)
    assert np.allclose(a.predict(xs), [b.predict(x)[0] for x in xs])


def test_a_small_table_counts_its_collisions() -> None:
    cmac = Cmac(CmacConfig(widths=(0.01,), layers=4, table_size=16, alpha=0.1))
    cmac.update(np.linspace(0, 10, 200)[:, None], 1.0)
    assert cmac.collisions > 0
    roomy = Cmac(CmacConfig(widths=(0.01,), layers=4, table_size=1 << 20, alpha=0.1))
    roomy.update(np.linspace(0, 1, 20)[:, None], 1.0)
    assert roomy.collisions == 0


def test_bad_inputs_are_refused() -> None:
    with pytest.raises(ValueError, match="widths"):
        CmacConfig(widths=(0.1, 0.0))
    cmac = Cmac(CmacConfig(widths=(0.1,), layers=2, table_size=64))
    with pytest.raises(ValueError, match="shape"):
        cmac.predict([[0.1, 0.2]])
    with pytest.raises(ValueError, match="finite"):
        cmac.update([[np.nan]], 1.0)

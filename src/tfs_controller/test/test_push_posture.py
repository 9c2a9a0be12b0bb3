"""The push posture: a sensed push walked as its equivalent slope (tfs_controller.core.push_posture)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tfs_controller.core.push_posture import PushPosture, PushPostureConfig, equivalent_slope_rad
from tfs_controller.core.slope_adaptation import load_slope_model

MASS_KG = 36.0


@given(st.floats(-500.0, 500.0), st.floats(0.1, 3.0))
def test_the_equivalent_slope_opposes_the_push_and_is_odd(force_n: float, gain: float) -> None:
    a = equivalent_slope_rad(force_n, MASS_KG, gain)
    assert abs(a) < math.pi / 2
    assert a == pytest.approx(-equivalent_slope_rad(-force_n, MASS_KG, gain))
    if -gain * force_n / (MASS_KG * 9.81) > 0:  # a backward push the float resolves (not a subnormal one)
        assert a > 0  # pushed back: uphill
    assert math.tan(a) == pytest.approx(-gain * force_n / (MASS_KG * 9.81), rel=1e-9, abs=1e-12)


def _posture(**config: float | bool) -> PushPosture:
    model = load_slope_model(pattern="x_sym")
    assert model is not None
    return PushPosture(model, MASS_KG, PushPostureConfig(**config))  # type: ignore[arg-type]


def test_a_backward_push_gets_the_up_slope_posture_then_the_basic_one_after_the_hold() -> None:
    posture = _posture(filter_s=0.0, threshold_n=8.0, hold_s=0.3, gain=1.0)
    assert posture.update(0.0, 0.0) is None and not posture.active
    change = posture.update(-40.0, 0.001)
    model = load_slope_model(pattern="x_sym")
    assert model is not None
    expected = model.offsets(equivalent_slope_rad(-40.0, MASS_KG))
    assert expected is not None and change == (round(expected[0], 3), round(expected[1], 3))
    assert posture.update(-40.0, 0.002) is None  # unchanged: nothing to send
    assert posture.update(0.0, 0.2) is None and posture.active  # within the hold
    assert posture.update(0.0, 0.302) == (None, None) and not posture.active


def test_offsets_are_the_posture_in_force_and_each_push_counts_once() -> None:
    posture = _posture(filter_s=0.0, threshold_n=8.0, hold_s=0.3, gain=1.0)
    assert posture.offsets is None and posture.activations == 0
    first = posture.update(-40.0, 0.0)
    assert posture.offsets == first and posture.activations == 1
    posture.update(-50.0, 0.1)  # a stronger push: another posture, the same activation
    assert posture.offsets != first and posture.activations == 1
    posture.update(0.0, 0.5)
    assert posture.offsets is None
    posture.update(-40.0, 1.0)
    assert posture.activations == 2


def test_forward_pushes_and_small_forces_leave_the_pattern() -> None:
    posture = _posture(filter_s=0.0)
    assert posture.update(60.0, 0.0) is None  # backward_only
    assert posture.update(-5.0, 0.1) is None  # below the threshold
    both = _posture(filter_s=0.0, backward_only=False)
    assert both.update(60.0, 0.0) is not None  # a down-slope posture


def test_the_filter_delays_a_step_in_the_force() -> None:
    # gain 3: the slope leaves the flat band (2 deg) at 4 N, so the threshold decides
    posture = _posture(filter_s=0.08, threshold_n=8.0, gain=3.0)
    ticks = 0
    while posture.update(-40.0, ticks * 0.001) is None:
        ticks += 1
    # 40 (1 - exp(-t / 0.08)) > 8 after t = 0.08 ln(1.25) = 17.9 ms
    assert 16 <= ticks <= 19


@pytest.mark.parametrize("field", ["gain", "filter_s", "threshold_n", "hold_s"])
def test_a_negative_or_nan_setting_is_refused(field: str) -> None:
    for bad in (-1.0, math.nan):
        with pytest.raises(ValueError, match=field):
            PushPostureConfig(**{field: bad})  # type: ignore[arg-type]


def test_the_shipped_settings_file_holds_the_documented_defaults() -> None:
    assert PushPostureConfig.from_yaml() == PushPostureConfig()


@pytest.mark.parametrize(("text", "message"), [
    ("gain: 1.0\nspeed: 2\n", "unknown push posture settings \\['speed'\\]"),
    ("hold_s: -0.1\n", "hold_s must be a finite number >= 0"),
    ("threshold_n: ten\n", "threshold_n must be a finite number >= 0"),
    ("backward_only: 1\n", "backward_only must be true or false"),
    ("- 1\n", "expected a mapping"),
])
def test_a_bad_settings_file_is_refused_naming_it(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "posture.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError, match=message) as err:
        PushPostureConfig.from_yaml(path)
    assert str(path) in str(err.value)

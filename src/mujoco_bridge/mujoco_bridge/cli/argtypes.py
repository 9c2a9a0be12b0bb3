"""argparse ``type=`` functions for numbers with a physical meaning.

argparse turns their ValueError into ``tfs CMD: error: argument --X: ...`` and exit 2, so an
impossible number (NaN, a negative duration, a zero step) is refused before anything starts.
"""

from __future__ import annotations

import argparse
import math

from mujoco_bridge.core.errors import ConfigError


def finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number")
    return value


def positive_float(text: str) -> float:
    value = finite_float(text)
    if value <= 0.0:
        raise argparse.ArgumentTypeError(f"{text!r}: must be greater than 0")
    return value


def nonnegative_float(text: str) -> float:
    value = finite_float(text)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f"{text!r}: must be 0 or more")
    return value


def float_list(text: str, option: str, expected: str) -> tuple[float, ...]:
    """``A,B,C`` as floats; a ConfigError naming ``option`` (one line, exit 2) when one is not a
    number, ``expected`` saying what was asked for."""
    try:
        return tuple(float(v) for v in text.split(","))
    except ValueError as err:
        raise ConfigError(option, "value", f"{text!r}: expected {expected}") from err

"""A sensed push walked as the slope it is equivalent to (beyond the thesis; thesis 5.3's regressions).

For an inverted pendulum a constant horizontal force f on the centre of mass adds to gravity: the
robot is pushed as if it stood on ground inclined by ``atan(-f / (M g))`` to the resultant (a
backward push is an up-slope). Thesis 5.3 adapts the leg pattern to a slope through the c_h, c_k
regressions of eqs 5.16-5.17 (``tfs_controller.core.slope_adaptation``); here the same
regressions take the push's equivalent slope, so a backward push gets the up-slope posture while
it lasts and the basic pattern comes back ``hold_s`` after it ends.

The force is the push-force observer's estimate (``push_force``: sensed only), smoothed by a
first-order filter of ``filter_s`` (the observer jumps at touch-downs) and ignored below
``threshold_n``. Measured (README, Learning): with the shipped x_sym regressions, backward pushes
started at 13 instants over one step are walked through at about twice as many instants.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from mujoco_bridge.core.robot import RobotSpec
from tfs_controller.core.low_pass import LowPass
from tfs_controller.core.settings_file import check_non_negative, settings_from_yaml
from tfs_controller.core.slope_adaptation import SlopeModel, load_slope_model

G = 9.81
CONFIG_FILE = Path(__file__).resolve().parent.parent / "config" / "push_posture.yaml"


@dataclass(frozen=True)
class PushPostureConfig:
    gain: float = 1.25  # the equivalent slope of gain x f: the observer reads pushes ~20 % low (README)
    filter_s: float = 0.08  # time constant of the force's first-order filter
    threshold_n: float = 8.0  # a filtered force below this is no push
    hold_s: float = 0.3  # the push posture is kept this long after the push is no longer sensed
    backward_only: bool = True  # forward pushes the basic pattern walks through by itself (README)

    def __post_init__(self) -> None:
        check_non_negative(self, ("gain", "filter_s", "threshold_n", "hold_s"), "push posture")
        if not isinstance(self.backward_only, bool):
            raise ValueError(f"push posture backward_only must be true or false, got {self.backward_only!r}")

    @classmethod
    def from_yaml(cls, path: Path | str = CONFIG_FILE) -> PushPostureConfig:
        """The settings of a YAML file (the shipped config/push_posture.yaml by default); ValueError
        naming the file for an unknown or bad setting."""
        return settings_from_yaml(cls, path, "push posture")


def equivalent_slope_rad(force_n: float, mass_kg: float, gain: float = 1.0) -> float:
    """The slope (rad, uphill +) a horizontal force ``gain * force_n`` (forward +) on the CoM of a
    robot of ``mass_kg`` is equivalent to: gravity and the force together, tilted."""
    return math.atan(-gain * force_n / (mass_kg * G))


class PushPosture:
    """``update`` every control tick with the sensed force; it returns the pattern's (c_h, c_k) when
    the posture changes ((None, None): back to the basic pattern's), else None."""

    def __init__(self, model: SlopeModel, mass_kg: float, config: PushPostureConfig | None = None,
                 dt_s: float = 0.001) -> None:
        self.model, self.mass_kg = model, mass_kg
        self.config = config or PushPostureConfig.from_yaml()
        c = self.config
        self._dt_s = dt_s
        self.force_filter = LowPass(c.filter_s)
        self._last_sensed_s = -math.inf
        self._offsets: tuple[float, float] | None = None
        self.activations = 0  # times the posture was taken from the basic pattern's (for reports)

    def update(self, force_n: float, t_s: float) -> tuple[float | None, float | None] | None:
        c = self.config
        f = self.force_filter.update(force_n, self._dt_s)
        pushed = abs(f) > c.threshold_n and (f < 0.0 or not c.backward_only)
        if pushed:
            self._last_sensed_s = t_s
            offsets = self.model.offsets(equivalent_slope_rad(f, self.mass_kg, c.gain))
        elif t_s - self._last_sensed_s < c.hold_s:
            return None
        else:
            offsets = None
        key = None if offsets is None else (round(offsets[0], 3), round(offsets[1], 3))
        if key == self._offsets:
            return None
        if self._offsets is None:
            self.activations += 1
        self._offsets = key
        return (None, None) if key is None else key

    @property
    def active(self) -> bool:
        """The push posture is in force."""
        return self._offsets is not None

    @property
    def offsets(self) -> tuple[float, float] | None:
        """The (c_h, c_k) in force; None: the basic pattern's."""
        return self._offsets


def push_posture_for(robot: RobotSpec, pattern_name: str, config: PushPostureConfig | None = None) -> PushPosture:
    """The push posture of a basic pattern (its slope regressions; ``config`` None: the shipped
    config/push_posture.yaml); ValueError when it has none."""
    model = load_slope_model(pattern=pattern_name)
    if model is None or model.up is None:
        raise ValueError(f"pattern {pattern_name!r} has no up-slope regression in config/slope_regression.yaml "
                         "(tfs sweep slope fits one): no push posture")
    return PushPosture(model, robot.total_mass_kg(), config)

"""A stiffer stance knee while a push is sensed (beyond the thesis; issue 13).

Measured on NUSBIP-I (README, Learning): under backward pushes the basic gait is lost as the
stance knee gives, and the stance knee's eq 4.3 gains (kp and kd together) taken 1.75 times
roughly double the push starts over one step that the robot walks through. Stiffer all the
time would change every unpushed walk; so the reflex raises them only while a push is sensed
and ``hold_s`` after, from the push-force observer's estimate (``push_force``: encoders, IMU,
ankle force/torque sensors; never ground truth), smoothed by a first-order filter of
``filter_s`` (the estimate jumps at touch-downs) and ignored below ``threshold_n``. Unpushed,
the observer stays below the threshold and the gait is the basic one, tick for tick.

Pure: the in-process hook (``tfs_learning.stride_runner``) and the controller node (parameter
``push_stiffness``) feed it the same estimate every tick and set the gains it returns.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

from tfs_controller.core.gains import WalkingGains
from tfs_controller.core.low_pass import LowPass
from tfs_controller.core.settings_file import check_non_negative, settings_from_yaml

CONFIG_FILE = Path(__file__).resolve().parent.parent / "config" / "push_stiffness.yaml"
SCALED = ("stance_knee_kp_nm_rad", "stance_knee_kd_nm_s_rad")
SCALE_MAX = 10.0


@dataclass(frozen=True)
class PushStiffnessConfig:
    stance_knee_scale: float = 1.75  # the stance knee's kp and kd, times this, while a push is sensed
    filter_s: float = 0.08  # time constant of the estimate's first-order filter (s)
    threshold_n: float = 8.0  # a filtered estimate below this is no push (N)
    hold_s: float = 0.5  # the stiff knee is kept this long after the push is no longer sensed (s)

    def __post_init__(self) -> None:
        check_non_negative(self, ("stance_knee_scale", "filter_s", "threshold_n", "hold_s"), "push stiffness")
        if not 0.0 < self.stance_knee_scale <= SCALE_MAX:
            raise ValueError(f"push stiffness stance_knee_scale must be in (0, {SCALE_MAX:g}], "
                             f"got {self.stance_knee_scale!r}")

    @classmethod
    def from_yaml(cls, path: Path | str = CONFIG_FILE) -> PushStiffnessConfig:
        """The settings of a YAML file (the shipped config/push_stiffness.yaml by default); ValueError
        naming the file for an unknown or bad setting."""
        return settings_from_yaml(cls, path, "push stiffness")


class PushStiffness:
    """The reflex of the module docstring: ``update`` every tick; when it says the reflex switched,
    the controller takes ``applied(gains)`` of the gains it would otherwise use."""

    def __init__(self, config: PushStiffnessConfig | None = None) -> None:
        self.config = config or PushStiffnessConfig.from_yaml()
        self.force_filter = LowPass(self.config.filter_s)
        self.active = False
        self.activations = 0  # times the stiff knee was switched on (for reports)
        self._since_sensed_s = math.inf

    def update(self, force_n: float, dt_s: float) -> bool:
        """One tick with the observer's estimate (N): whether the reflex switched on or off."""
        c = self.config
        filtered_n = self.force_filter.update(float(force_n), dt_s)
        self._since_sensed_s = 0.0 if abs(filtered_n) >= c.threshold_n else self._since_sensed_s + dt_s
        on = self._since_sensed_s <= c.hold_s
        if on == self.active:
            return False
        self.active = on
        self.activations += int(on)
        return True

    def applied(self, gains: WalkingGains) -> WalkingGains:
        """``gains`` as the reflex has them now: stiffened while it is on."""
        return stiffened(gains, self.config.stance_knee_scale) if self.active else gains


def stiffened(gains: WalkingGains, scale: float) -> WalkingGains:
    """``gains`` with the stance knee's kp and kd times ``scale``."""
    return dataclasses.replace(gains, **{name: getattr(gains, name) * scale for name in SCALED})

"""Declarative node parameters: name, default, unit, range; checked without rclpy.

Every node declares its parameters from a tuple of ParamSpec, so the README
table, the descriptors and the refusal of bad values all come from one place.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

ParamValue = bool | int | float | str | list[str] | list[float]


@dataclass(frozen=True)
class ParamSpec:
    name: str
    default: ParamValue
    description: str
    unit: str = ""
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = field(default_factory=tuple)
    read_only: bool = False  # only settable at start (--ros-args -p / params file)

    def check(self, value: object) -> str | None:
        """None when ``value`` is acceptable, else the reason it is refused."""
        wrong_type = self._type_reason(value)
        if wrong_type is not None:
            return wrong_type
        if isinstance(value, float) and not math.isfinite(value):
            return f"{self.name} must be finite, got {value}"
        if isinstance(value, list) and any(isinstance(v, float) and not math.isfinite(v) for v in value):
            return f"{self.name} must hold finite numbers only"
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            if self.low is not None and value < self.low:
                return f"{self.name} = {value} is below its minimum {self.low} {self.unit}".rstrip()
            if self.high is not None and value > self.high:
                return f"{self.name} = {value} is above its maximum {self.high} {self.unit}".rstrip()
        if self.choices and value not in self.choices:
            return f"{self.name} must be one of {', '.join(self.choices)}, got {value!r:.80}"
        return None

    def _type_reason(self, value: object) -> str | None:
        """The type the default has (rclpy refuses others at its services too, but the pure check
        must not pass a string for a number). A whole number is taken for a double, as typed."""
        d = self.default
        if isinstance(d, bool):
            ok = isinstance(value, bool)
        elif isinstance(d, int):
            ok = isinstance(value, int) and not isinstance(value, bool)
        elif isinstance(d, float):
            ok = isinstance(value, int | float) and not isinstance(value, bool)
        elif isinstance(d, str):
            ok = isinstance(value, str)
        else:
            ok = isinstance(value, list | tuple)
        return None if ok else f"{self.name} must be a {type(d).__name__}, got {type(value).__name__} {value!r:.80}"

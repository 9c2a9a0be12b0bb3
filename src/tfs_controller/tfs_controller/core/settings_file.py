"""A frozen settings dataclass read from a YAML file, validated once at the edge."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, TypeVar

from mujoco_bridge.core.data_file import read_yaml

T = TypeVar("T")


def settings_from_yaml(cls: type[T], path: Path | str, what: str) -> T:
    """``cls(**mapping)`` from the YAML file ``path``; ValueError naming the file for a file that is
    unreadable or not a mapping, an unknown key or a value ``cls`` refuses (``what``: "push
    posture", ...)."""
    data = read_yaml(Path(path)) or {}
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping of {what} settings")
    unknown = set(data) - {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    if unknown:
        raise ValueError(f"{path}: unknown {what} settings {sorted(unknown)}")
    try:
        return cls(**data)
    except (TypeError, ValueError) as err:
        raise ValueError(f"{path}: {err}") from None


def check_non_negative(settings: Any, names: tuple[str, ...], what: str) -> None:
    """ValueError unless each named field is a finite number >= 0 (a bool is not a number here)."""
    for name in names:
        value = getattr(settings, name)
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and value >= 0.0):
            raise ValueError(f"{what} {name} must be a finite number >= 0, got {value!r}")

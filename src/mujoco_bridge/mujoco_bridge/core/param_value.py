"""Parsing a parameter value typed on the command line (as ``ros2 param set`` does)."""

from __future__ import annotations

import math
from typing import Any

import yaml

_SPECIAL_FLOATS = {"nan": math.nan, "inf": math.inf, "+inf": math.inf, "-inf": -math.inf}


def parse_cli_value(text: str, current: Any = None) -> Any:
    """YAML scalar or list; ``nan``/``inf`` are floats (the node refuses them with a reason,
    rather than the service failing on a type mismatch); a whole number sent to a float
    parameter becomes a float, as a user typing ``5`` for 5.0 means."""
    key = text.strip().lower()
    if key in _SPECIAL_FLOATS:
        return _SPECIAL_FLOATS[key]
    if isinstance(current, float):
        try:
            return float(text)  # YAML 1.1 reads 1e9 as text; a number is meant
        except ValueError:
            pass
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    if value is None:
        return text
    if isinstance(current, float) and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value

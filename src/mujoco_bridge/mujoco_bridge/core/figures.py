"""Summary figures as reports print them: one rounding for every command.

Figures carry 4 decimals: 0.1 mm, 0.1 ms, 0.1 mm/s, 1e-4 rad. That is as fine
as the runs resolve (1 kHz ticks; a median of two tick intervals ends in .5 ms)
and drops float noise such as 15.001000000000001 s. JSON and printed lines
both take the rounded value, so they agree digit for digit.
"""

from __future__ import annotations

import math
from typing import Any

FIGURE_DECIMALS = 4


def rounded(value: Any, decimals: int = FIGURE_DECIMALS) -> Any:
    """``value`` with every float (inside dicts, lists and tuples too) rounded; NaN and inf become None."""
    if isinstance(value, bool) or value is None or isinstance(value, int | str):
        return value
    if isinstance(value, float):
        return round(value, decimals) + 0.0 if math.isfinite(value) else None  # + 0.0: no -0.0
    if isinstance(value, dict):
        return {k: rounded(v, decimals) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [rounded(v, decimals) for v in value]
    if hasattr(value, "item"):  # a numpy scalar
        return rounded(value.item(), decimals)
    return value

"""Pattern YAML files: the library in ``patterns/`` and files written by ``tfs optimize``.

Required fields: ``chromosome`` (19 numbers, ``[A1..A5, B1..B5, C1..C5, c_h,
c_k, t1, t2]``) and ``omega_h_rad_s``. Optional: ``R_I``, ``R_II`` (default
1), ``c_h``, ``c_k`` (overrides), ``slope_rad`` / terrain / robot / objective
metadata, ``source`` (the thesis equation it comes from).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mujoco_bridge.core.data_file import read_named_yaml
from mujoco_bridge.core.errors import ConfigError
from tfs_pattern_gen.core.tfs import N_GENES, TfsPattern

PATTERNS_DIR = Path(__file__).resolve().parent.parent / "patterns"


@dataclass(frozen=True)
class PatternFile:
    """A loaded pattern and the metadata that came with it."""

    name: str
    pattern: TfsPattern
    slope_rad: float = 0.0
    meta: dict[str, Any] = field(default_factory=dict)


def _finite(value: Any) -> bool:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:  # a whole number beyond any float
        return False


def _number(value: Any, source: str, name: str, positive: bool = False) -> float:
    if not _finite(value):
        raise ConfigError(source, name, f"must be a finite number, got {value!r:.80}")
    if positive and value <= 0:
        raise ConfigError(source, name, f"must be > 0, got {value!r}")
    return float(value)


def pattern_from_dict(data: Any, source: str) -> PatternFile:
    """Validate a parsed pattern file; raise ConfigError(source, field, reason)."""
    if not isinstance(data, dict):
        raise ConfigError(source, "<root>", "must be a mapping")
    for key in ("chromosome", "omega_h_rad_s"):
        if key not in data:
            raise ConfigError(source, key, "missing")
    chrom = data["chromosome"]
    if not isinstance(chrom, list) or len(chrom) != N_GENES:
        raise ConfigError(source, "chromosome", f"must be a list of {N_GENES} numbers")
    x = np.array([_number(v, source, f"chromosome[{i}]") for i, v in enumerate(chrom)])
    omega = _number(data["omega_h_rad_s"], source, "omega_h_rad_s", positive=True)
    kw: dict[str, float | None] = {}
    for key in ("R_I", "R_II"):
        kw[key] = _number(data.get(key, 1.0), source, key, positive=True)
    for key in ("c_h", "c_k"):
        kw[key] = None if data.get(key) is None else _number(data[key], source, key)
    slope = _number(data.get("slope_rad", 0.0), source, "slope_rad")
    try:
        pattern = TfsPattern(x, omega, **kw)  # type: ignore[arg-type]
    except ValueError as exc:
        raise ConfigError(source, "chromosome", str(exc)) from exc
    meta = {k: v for k, v in data.items() if k not in ("chromosome", "omega_h_rad_s", *kw, "slope_rad")}
    return PatternFile(str(data.get("name", Path(source).stem)), pattern, slope, meta)


def load_pattern(name_or_path: str | Path) -> PatternFile:
    """Load ``patterns/NAME.yaml`` by bare name (e.g. ``x_sym``) or a pattern file by path."""
    data, source = read_named_yaml(name_or_path, PATTERNS_DIR, "pattern")
    return pattern_from_dict(data, source)


def save_pattern(path: Path, data: dict[str, Any]) -> None:
    """Write a pattern file (validated first, so what is written loads back)."""
    pattern_from_dict(data, str(path))
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")

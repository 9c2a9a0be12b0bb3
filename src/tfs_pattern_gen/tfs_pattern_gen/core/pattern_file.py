"""Pattern YAML files: the library in ``patterns/`` and files written by ``tfs optimize``.

Required fields: ``chromosome`` (19 numbers, ``[A1..A5, B1..B5, C1..C5, c_h,
c_k, t1, t2]``) and ``omega_h_rad_s``. Optional: ``R_I``, ``R_II`` (default
1), ``c_h``, ``c_k`` (overrides), ``slope_rad`` / terrain / robot / objective
metadata, ``source`` (the thesis equation it comes from).

A 3D pattern (for a ``model: 3d`` robot) has 24 genes, ``[D1..D5, A1..A5, B1..B5,
C1..C5, c_h, c_k, t1, t2]`` as eq 6.9 prints them: D the hip-roll TFS of eq 6.8. Its
optional ``frontal`` mapping sets eq 6.8's ``R`` and ``c``, or eq 6.11's ``c1``, ``R1``,
``c2`` (all three), and/or ``damping: {R_y, phi, k_d, k_p}``: strategy 2's damping force generator
(eqs 7.1-7.3, ``core.frontal.DampingPattern``; R_y in m, phi in m/s, k_d in N m s/m, k_p in
N m/m; phi defaults to 0, k_p to 0 (eq 7.3 as the thesis runs it), R_y and k_d are required).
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
from tfs_pattern_gen.core.frontal import (
    MAX_K_D_NM_S_M,
    MAX_K_P_NM_M,
    MAX_PHI_M_S,
    MAX_R_Y_M,
    N_FRONTAL_GENES,
    DampingPattern,
    FrontalPattern,
)
from tfs_pattern_gen.core.tfs import I_CH, I_CK, N_GENES, TfsPattern

PATTERNS_DIR = Path(__file__).resolve().parent.parent / "patterns"


@dataclass(frozen=True)
class PatternFile:
    """A loaded pattern and the metadata that came with it."""

    name: str
    pattern: TfsPattern
    slope_rad: float = 0.0
    meta: dict[str, Any] = field(default_factory=dict)
    frontal: FrontalPattern | None = None  # 3D patterns only

    @property
    def is_3d(self) -> bool:
        return self.frontal is not None

    def check_robot(self, robot_name: str, robot_is_3d: bool) -> None:
        """ValueError (one line) when a 3D pattern meets a planar robot or the reverse."""
        if self.is_3d and not robot_is_3d:
            raise ValueError(f"pattern {self.name} is 3D (24 genes, with a hip-roll TFS) but robot {robot_name} "
                             "is planar: use a 3D robot (hoap1, nusbip3d) or a 19-gene pattern")
        if robot_is_3d and not self.is_3d:
            raise ValueError(f"pattern {self.name} is planar (19 genes) but robot {robot_name} is 3D: use a 3D "
                             "pattern (24 genes, e.g. x_hoap)")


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
    n_3d = N_FRONTAL_GENES + N_GENES
    if not isinstance(chrom, list) or len(chrom) not in (N_GENES, n_3d):
        raise ConfigError(source, "chromosome", f"must be a list of {N_GENES} numbers (planar) or {n_3d} (3D, "
                          "D1..D5 first)")
    genes = np.array([_number(v, source, f"chromosome[{i}]") for i, v in enumerate(chrom)])
    x = genes[-N_GENES:]
    frontal = _frontal(data.get("frontal"), genes[:N_FRONTAL_GENES], source) if len(genes) == n_3d else None
    if frontal is None and "frontal" in data:
        raise ConfigError(source, "frontal", f"only a 3D pattern ({n_3d} genes) has a frontal part")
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
    meta = {k: v for k, v in data.items() if k not in ("chromosome", "omega_h_rad_s", *kw, "slope_rad", "frontal")}
    return PatternFile(str(data.get("name", Path(source).stem)), pattern, slope, meta, frontal)


def _frontal(value: Any, d: np.ndarray, source: str) -> FrontalPattern:
    data = {} if value is None else value
    if not isinstance(data, dict):
        raise ConfigError(source, "frontal", "must be a mapping (R, c, or c1, R1, c2)")
    unknown = sorted(set(data) - {"R", "c", "c1", "R1", "c2", "damping"}, key=str)
    if unknown:
        raise ConfigError(source, f"frontal.{unknown[0]}", "unknown field (expected R, c, or c1, R1, c2, "
                          "and damping)")
    halves_given = [k for k in ("c1", "R1", "c2") if k in data]
    if halves_given and len(halves_given) != 3:
        missing = next(k for k in ("c1", "R1", "c2") if k not in data)
        raise ConfigError(source, f"frontal.{missing}", "missing (eq 6.11 needs c1, R1 and c2 together)")
    halves = tuple(_number(data[k], source, f"frontal.{k}") for k in ("c1", "R1", "c2")) if halves_given else None
    damping = _damping(data["damping"], source) if "damping" in data else None
    try:
        return FrontalPattern(tuple(float(v) for v in d), _number(data.get("R", 1.0), source, "frontal.R"),
                              _number(data.get("c", 0.0), source, "frontal.c"), halves,  # type: ignore[arg-type]
                              damping)
    except ValueError as exc:
        raise ConfigError(source, "frontal", str(exc)) from exc


# frontal.damping's file names -> (DampingPattern field, lower bound, upper bound, lower bound included)
_DAMPING_FIELDS = {
    "R_y": ("r_y_m", 0.0, MAX_R_Y_M, True),
    "phi": ("phi_m_s", -MAX_PHI_M_S, MAX_PHI_M_S, True),
    "k_d": ("k_d_nm_s_m", 0.0, MAX_K_D_NM_S_M, False),
    # beyond the thesis: eq 7.3's spring, tau' = k_p (y_hat - y) + k_d (y_dot_hat - y_dot); 0 as printed
    "k_p": ("k_p_nm_m", 0.0, MAX_K_P_NM_M, True),
}
_DAMPING_OPTIONAL = ("phi", "k_p")


def _damping(value: Any, source: str) -> DampingPattern:
    """``frontal.damping: {R_y (m), phi (m/s, default 0), k_d (N m s/m), k_p (N m/m, default 0)}``
    (eqs 7.1-7.3)."""
    if not isinstance(value, dict):
        raise ConfigError(source, "frontal.damping", "must be a mapping (R_y, phi, k_d, k_p)")
    unknown = sorted(set(value) - set(_DAMPING_FIELDS), key=str)
    if unknown:
        raise ConfigError(source, f"frontal.damping.{unknown[0]}", "unknown field (expected R_y, phi, k_d, k_p)")
    kw: dict[str, float] = {}
    for key, (name, lo, hi, closed) in _DAMPING_FIELDS.items():
        where = f"frontal.damping.{key}"
        if key not in value:
            if key in _DAMPING_OPTIONAL:
                continue
            raise ConfigError(source, where, "missing")
        v = _number(value[key], source, where)
        if v > hi or v < lo or (v == lo and not closed):
            raise ConfigError(source, where, f"must be within {'[' if closed else '('}{lo:g}, {hi:g}], got {v!r}")
        kw[name] = v
    try:
        return DampingPattern(**kw)
    except ValueError as exc:  # the bounds above are DampingPattern's: not reached
        raise ConfigError(source, "frontal.damping", str(exc)) from exc


def load_pattern(name_or_path: str | Path) -> PatternFile:
    """Load ``patterns/NAME.yaml`` by bare name (e.g. ``x_sym``) or a pattern file by path."""
    data, source = read_named_yaml(name_or_path, PATTERNS_DIR, "pattern")
    return pattern_from_dict(data, source)


def save_pattern(path: Path, data: dict[str, Any]) -> None:
    """Write a pattern file (validated first, so what is written loads back)."""
    pattern_from_dict(data, str(path))
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")


def sagittal_values(pattern: TfsPattern) -> dict[str, float]:
    """A pattern's sagittal online parameters (pattern_gen_params): omega_h, R_I, R_II and the
    posture it walks (its c_h / c_k overrides, else the chromosome's genes)."""
    x = pattern.effective_chromosome()
    return {"omega_h_rad_s": pattern.omega_h_rad_s, "R_I": pattern.R_I, "R_II": pattern.R_II,
            "c_h_rad": float(x[I_CH]), "c_k_rad": float(x[I_CK])}


def online_values(pf: PatternFile) -> dict[str, float]:
    """The online parameters a pattern file starts /tfs_pattern_gen with: ``sagittal_values`` and,
    for a 3D file, its frontal R, c, c1 (eq 6.11) and phi (a damping reference)."""
    values = sagittal_values(pf.pattern)
    f = pf.frontal
    if f is not None:
        values.update(frontal_r=f.r, frontal_c_rad=f.c)
        if f.halves is not None:
            values["frontal_c1_rad"] = f.halves[0]
        if f.damping is not None:
            values["frontal_phi_m_s"] = f.damping.phi_m_s
    return values

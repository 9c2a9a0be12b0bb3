"""Scenario files: what a run is (robot, terrain, duration, pushes, which launch file)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.pushes import Push, parse_push

_FIELDS = {"name", "launch", "robot", "terrain", "duration_s", "pushes", "description", "pattern", "v0_mps"}


def workspace_dir() -> Path:
    """``ros2_ws/``: $TFS_WORKSPACE, else found above the working directory or this source."""
    env = os.environ.get("TFS_WORKSPACE")
    if env:
        return Path(env)
    for start in (Path.cwd(), Path(__file__).resolve()):
        for d in (start, *start.parents):
            if (d / "ros2_ws" / "scenarios").is_dir():
                return d / "ros2_ws"
    raise ConfigError("ros2_ws", "scenarios", "workspace not found; set TFS_WORKSPACE")


@dataclass(frozen=True)
class Scenario:
    name: str
    source: Path
    launch_file: Path
    robot: str = "nusbip"
    terrain: str = "flat"
    duration_s: float = 10.0
    pushes: tuple[Push, ...] = field(default_factory=tuple)
    pattern: str | None = None  # walking scenarios: the pattern to follow
    v0_mps: float | None = None  # walking scenarios: start at a right touch-down at this speed

    def launch_args(self) -> dict[str, str]:
        extra = {} if self.pattern is None else {"pattern": self.pattern}
        return {
            **extra,
            "robot": self.robot,
            "terrain": self.terrain,
            "duration_s": repr(float(self.duration_s)),
            "pushes": ",".join(f"{p.start_s}:{p.end_s}:{p.force_n}" for p in self.pushes),
            "scenario": self.name,
        }


def load_scenario(name_or_path: str) -> Scenario:
    """A bare name is looked up in ``ros2_ws/scenarios/NAME.yaml``."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = workspace_dir() / "scenarios" / f"{name_or_path}.yaml"
    source = str(path)
    try:
        doc: Any = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ConfigError(source, "file", "scenario not found") from None
    except yaml.YAMLError as err:
        raise ConfigError(source, "file", f"not valid YAML ({err.__class__.__name__})") from None
    if not isinstance(doc, dict):
        raise ConfigError(source, "file", "expected a mapping")
    extra = set(doc) - _FIELDS
    if extra:
        raise ConfigError(source, sorted(extra)[0], f"unknown field (known: {', '.join(sorted(_FIELDS))})")
    try:
        duration = float(doc.get("duration_s", 10.0))
    except (TypeError, ValueError):
        raise ConfigError(source, "duration_s", "must be a number of seconds") from None
    if not (math.isfinite(duration) and duration > 0.0):
        raise ConfigError(source, "duration_s", f"must be positive and finite, got {duration}")
    pushes = []
    for i, item in enumerate(doc.get("pushes") or []):
        if isinstance(item, dict):
            try:
                pushes.append(Push(float(item["start_s"]), float(item["end_s"]), float(item["force_n"])))
            except (KeyError, TypeError, ValueError) as err:
                raise ConfigError(source, f"pushes[{i}]", f"needs start_s, end_s, force_n ({err})") from None
        else:
            pushes.append(parse_push(str(item), f"{source}: pushes[{i}]"))
    v0 = doc.get("v0_mps")
    if v0 is not None and not (isinstance(v0, int | float) and math.isfinite(v0)):
        raise ConfigError(source, "v0_mps", f"must be a finite speed in m/s, got {v0!r}")
    launch = Path(str(doc.get("launch", "stand.launch.yaml")))
    if not launch.is_absolute():
        launch = workspace_dir() / "launch" / launch
    return Scenario(
        name=str(doc.get("name", path.stem)),
        source=path,
        launch_file=launch,
        robot=str(doc.get("robot", "nusbip")),
        terrain=str(doc.get("terrain", "flat")),
        duration_s=duration,
        pushes=tuple(pushes),
        pattern=None if doc.get("pattern") is None else str(doc["pattern"]),
        v0_mps=None if v0 is None else float(v0),
    )

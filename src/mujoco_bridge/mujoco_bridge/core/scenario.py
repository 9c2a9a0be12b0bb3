"""Scenario files: what a run is (robot, terrain, duration, pushes, which launch file)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mujoco_bridge.core.data_file import read_yaml
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.pushes import Push, parse_push
from mujoco_bridge.core.terrain import parse_terrain

_FIELDS = {"name", "launch", "robot", "terrain", "duration_s", "pushes", "description", "pattern", "v0_mps",
           "parameter_changes", "supervisor", "start_hip_roll_rad", "start_roll_rate_rad_s", "agent",
           "heading_gain", "speed_stages"}
AGENTS = ("none", "balance", "stride")  # a scenario's learner (tfs walk --agent)
NODES = ("/tfs_pattern_gen", "/tfs_supervisor")  # nodes whose parameters a scenario may change


@dataclass(frozen=True)
class ParameterChange:
    """A time-tagged parameter change: at ``t_s`` (episode time) set ``node``'s ``name`` to ``value``."""

    t_s: float
    node: str
    name: str
    value: float | bool | str


@dataclass(frozen=True)
class SpeedStage:
    """Variable-speed 3D walking (thesis 6.4, 7.3): from the ``at_step``-th touch-down on, walk
    ``pattern``, the basic pattern of another speed (its omega_h, R and frontal reference), with
    its own balance agent."""

    at_step: int
    pattern: str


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
    parameter_changes: tuple[ParameterChange, ...] = field(default_factory=tuple)
    supervisor: bool = True  # walking scenarios: run the gait-event supervisor (thesis ch. 5)
    # 3D walking scenarios: (stance hip roll rad, its rate rad/s) at the first touch-down; None: default
    lateral: tuple[float, float] | None = None
    agent: str = "none"  # walking scenarios: a learner in the walk (tfs walk --agent), its shipped policy
    heading_gain: float = 0.0  # 3D walking scenarios: the controller's heading hold (tfs walk --heading-gain)
    speed_stages: tuple[SpeedStage, ...] = field(default_factory=tuple)  # 3D: later basic patterns, by step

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
    if not path.is_file():
        raise ConfigError(source, "file", "scenario not found")
    doc: Any = read_yaml(path)
    if not isinstance(doc, dict):
        raise ConfigError(source, "file", "expected a mapping")
    extra = set(doc) - _FIELDS
    if extra:
        raise ConfigError(source, _field_name(sorted(extra, key=str)[0]),
                          f"unknown field (known: {', '.join(sorted(_FIELDS))})")
    for key in ("name", "launch", "robot", "terrain", "pattern"):
        if key in doc and not (key == "pattern" and doc[key] is None) and not (
                isinstance(doc[key], str) and doc[key].strip()):
            raise ConfigError(source, key, f"must be a non-empty string, got {_short(doc[key])}")
    if "terrain" in doc:
        try:
            parse_terrain(doc["terrain"])
        except ConfigError as err:  # names the spec's part; here the file and its field
            raise ConfigError(source, "terrain", f"{err.field}: {err.reason}") from None
    duration = doc.get("duration_s", 10.0)
    if isinstance(duration, bool) or not isinstance(duration, int | float):
        raise ConfigError(source, "duration_s", f"must be a number of seconds, got {_short(duration)}")
    try:
        duration = float(duration)
    except OverflowError:  # a whole number beyond any float
        duration = math.inf
    if not (math.isfinite(duration) and duration > 0.0):
        raise ConfigError(source, "duration_s", f"must be positive and finite, got {duration}")
    pushes = []
    push_items = doc.get("pushes") or []
    if not isinstance(push_items, list):
        raise ConfigError(source, "pushes", f"must be a list of pushes, got {_short(push_items)}")
    for i, item in enumerate(push_items):
        if isinstance(item, dict):
            try:
                pushes.append(Push(float(item["start_s"]), float(item["end_s"]), float(item["force_n"])))
            except (KeyError, TypeError, ValueError, OverflowError) as err:
                raise ConfigError(source, f"pushes[{i}]", f"needs start_s, end_s, force_n ({err})") from None
        else:
            try:
                pushes.append(parse_push(str(item), source))
            except ConfigError as err:
                raise ConfigError(source, f"pushes[{i}]", f"{item!r:.80}: {err.reason}") from None
    v0 = doc.get("v0_mps")
    if v0 is not None and not _finite(v0):
        raise ConfigError(source, "v0_mps", f"must be a finite speed in m/s, got {_short(v0)}")
    changes = _parameter_changes(doc.get("parameter_changes"), source)
    stages = speed_stages_from(doc.get("speed_stages"), source)
    supervisor = doc.get("supervisor", True)
    if not isinstance(supervisor, bool):
        raise ConfigError(source, "supervisor", f"must be true or false, got {supervisor!r}")
    agent = doc.get("agent", "none")
    if agent not in AGENTS:
        raise ConfigError(source, "agent", f"must be one of {', '.join(AGENTS)}, got {_short(agent)}")
    heading_gain = doc.get("heading_gain", 0.0)
    if not _finite(heading_gain) or not 0.0 <= heading_gain <= 1.0:
        raise ConfigError(source, "heading_gain", f"must be a number within 0 .. 1 (rad of swing hip yaw per rad "
                                                  f"of heading error), got {_short(heading_gain)}")
    lateral = None
    if "start_hip_roll_rad" in doc or "start_roll_rate_rad_s" in doc:
        for key in ("start_hip_roll_rad", "start_roll_rate_rad_s"):
            if key in doc and not _finite(doc[key]):
                raise ConfigError(source, key, f"must be a finite number, got {_short(doc[key])}")
        if "start_roll_rate_rad_s" not in doc:
            raise ConfigError(source, "start_roll_rate_rad_s", "missing (a lateral start gives both fields)")
        lateral = (float(doc.get("start_hip_roll_rad", 0.0)), float(doc["start_roll_rate_rad_s"]))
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
        parameter_changes=changes,
        supervisor=supervisor,
        lateral=lateral,
        agent=str(agent),
        heading_gain=float(heading_gain),
        speed_stages=stages,
    )


def _field_name(key: object) -> str:
    """A key as the message's FIELD: never empty, and one line."""
    return key if isinstance(key, str) and key.strip() and "\n" not in key else repr(key)


def _finite(value: object) -> bool:
    """A number (not a bool) that is a finite float (a whole number beyond any float is not)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def _short(value: object) -> str:
    return f"{value!r:.80}"


def _parameter_changes(items: Any, source: str) -> tuple[ParameterChange, ...]:
    """Validate ``parameter_changes``: a list of {t_s, node, name, value}, sorted by time."""
    if items is None:
        return ()
    if not isinstance(items, list):
        raise ConfigError(source, "parameter_changes", "must be a list of {t_s, node, name, value}")
    out = []
    for i, item in enumerate(items):
        where = f"parameter_changes[{i}]"
        if not isinstance(item, dict):
            raise ConfigError(source, where, "must be a mapping with t_s, node, name, value")
        missing = [k for k in ("t_s", "node", "name", "value") if k not in item]
        if missing:
            raise ConfigError(source, where, f"missing {', '.join(missing)}")
        extra = set(item) - {"t_s", "node", "name", "value"}
        if extra:
            raise ConfigError(source, f"{where}.{sorted(extra)[0]}", "unknown field (known: t_s, node, name, value)")
        t = item["t_s"]
        if not _finite(t) or t < 0:
            raise ConfigError(source, f"{where}.t_s", f"must be a time >= 0 in seconds, got {t!r}")
        node = item["node"]
        if node not in NODES:
            raise ConfigError(source, f"{where}.node", f"must be one of {', '.join(NODES)}, got {node!r}")
        name, value = item["name"], item["value"]
        if not isinstance(name, str) or not name:
            raise ConfigError(source, f"{where}.name", f"must be a parameter name, got {name!r}")
        if isinstance(value, int | float) and not isinstance(value, bool) and not _finite(value):
            raise ConfigError(source, f"{where}.value", f"must be finite, got {value!r}")
        if not isinstance(value, bool | int | float | str):
            raise ConfigError(source, f"{where}.value", f"must be a number, bool or string, got {value!r}")
        if node == "/tfs_pattern_gen" and (isinstance(value, bool) or not isinstance(value, int | float)):
            raise ConfigError(source, f"{where}.value", f"a pattern parameter takes a number, got {value!r}")
        out.append(ParameterChange(float(t), node, name, value if isinstance(value, bool | str) else float(value)))
    return tuple(sorted(out, key=lambda c: c.t_s))


def speed_stages_from(items: Any, source: str) -> tuple[SpeedStage, ...]:
    """Validate ``speed_stages``: a list of {at_step, pattern}, at_step >= 1 and increasing."""
    if items is None:
        return ()
    if not isinstance(items, list):
        raise ConfigError(source, "speed_stages", "must be a list of {at_step, pattern}")
    out: list[SpeedStage] = []
    for i, item in enumerate(items):
        where = f"speed_stages[{i}]"
        if not isinstance(item, dict) or set(item) != {"at_step", "pattern"}:
            raise ConfigError(source, where, f"must be a mapping with exactly at_step and pattern, got {_short(item)}")
        step, pattern = item["at_step"], item["pattern"]
        if isinstance(step, bool) or not isinstance(step, int) or step < 1:
            raise ConfigError(source, f"{where}.at_step", f"must be a touch-down count >= 1, got {_short(step)}")
        if out and step <= out[-1].at_step:
            raise ConfigError(source, f"{where}.at_step", f"must come after the stage before (at_step "
                                                          f"{out[-1].at_step}), got {step}")
        if not isinstance(pattern, str) or not pattern.strip():
            raise ConfigError(source, f"{where}.pattern", f"must be a pattern name or path, got {_short(pattern)}")
        out.append(SpeedStage(step, pattern))
    return tuple(out)

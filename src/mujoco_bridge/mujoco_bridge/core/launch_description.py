"""The subset of the ROS 2 YAML launch format that the project's graphs use.

Supported: ``arg`` (name, default), ``node`` (pkg, exec, name, param list of
``{from: FILE}`` or ``{name, value}``, ``on_exit: shutdown``), and the substitutions
``$(var NAME)`` and ``$(dirname)``. As in ROS 2 launch, a node with ``on_exit: shutdown`` ends
the run when it exits; the others may exit or die and the run goes on without them. A full
ROS install can run the same files with ``ros2 launch``; here ``tfs launch`` reads them.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from mujoco_bridge.core.errors import ConfigError

_SUBST = re.compile(r"\$\((var|dirname)(?:\s+([A-Za-z_][A-Za-z0-9_]*))?\)")


@dataclass(frozen=True)
class NodeLaunch:
    package: str
    executable: str
    name: str
    param_files: tuple[Path, ...] = ()
    params: dict[str, str] = field(default_factory=dict)
    on_exit: str = ""  # "shutdown": the run ends when this node exits (ROS 2 launch's on_exit)

    def ros_args(self) -> list[str]:
        """``--ros-args`` for this node: name, parameter files, then single values (these win)."""
        args = ["--ros-args", "-r", f"__node:={self.name}"]
        for f in self.param_files:
            args += ["--params-file", str(f)]
        for key, value in self.params.items():
            args += ["-p", f"{key}:={_ros_literal(value)}"]
        return args


@dataclass(frozen=True)
class ComposedLaunch(NodeLaunch):
    """Several nodes in one process (``tfs_composed``): each keeps its own ``--ros-args``."""

    parts: tuple[NodeLaunch, ...] = ()

    def ros_args(self) -> list[str]:
        args: list[str] = []
        for part in self.parts:
            args += ["--node", part.name, *part.ros_args()]  # the group is the node's own --ros-args
        return args


COMPOSED_NODES = ("mujoco_bridge", "tfs_controller")


def compose(nodes: list[NodeLaunch], names: tuple[str, ...] = COMPOSED_NODES) -> list[NodeLaunch]:
    """The nodes ``names`` (the bridge first) as one ``tfs_composed`` process where the bridge
    was (named ``mujoco_bridge``, so the run ends when it does); the other nodes unchanged.
    ValueError when the graph lacks one of them."""
    parts = {n.name: n for n in nodes if n.name in names}
    missing = [name for name in names if name not in parts]
    if missing:
        raise ValueError(f"composing needs nodes named {' and '.join(names)}; missing {', '.join(missing)}")
    composed = ComposedLaunch("tfs_controller", "tfs_composed", "mujoco_bridge", on_exit="shutdown",
                              parts=tuple(parts[name] for name in names))
    out: list[NodeLaunch] = []
    for n in nodes:
        if n.name == "mujoco_bridge":
            out.append(composed)
        elif n.name not in names:
            out.append(n)
    return out


def _ros_literal(value: str) -> str:
    """``-p`` parses its value as YAML: numbers and booleans pass as they are, any other
    text is quoted so it stays a string (an empty one included, not YAML null)."""
    if value.lower() in ("true", "false"):
        return value.lower()
    if value.startswith("[") and value.endswith("]"):
        return value  # a YAML list, e.g. initial_qpos
    try:
        float(value)
        return value
    except ValueError:
        return "'" + value.replace("'", "''") + "'"


def _substitute(text: str, args: dict[str, str], dirname: Path, source: str) -> str:
    def repl(m: re.Match[str]) -> str:
        if m.group(1) == "dirname":
            return str(dirname)
        name = m.group(2)
        if name not in args:
            raise ConfigError(source, f"$(var {name})", "no such launch argument")
        return args[name]

    return _SUBST.sub(repl, text)


def load_launch(path: Path, overrides: dict[str, str] | None = None) -> list[NodeLaunch]:
    """Nodes of a launch file, in start order, with its arguments resolved."""
    source = str(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ConfigError(source, "file", "not found") from None
    except yaml.YAMLError as err:
        raise ConfigError(source, "file", f"not valid YAML ({err.__class__.__name__})") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("launch"), list):
        raise ConfigError(source, "launch", "expected a top-level 'launch:' list")
    overrides = overrides or {}
    args: dict[str, str] = {}
    nodes: list[NodeLaunch] = []
    dirname = path.resolve().parent
    for i, entry in enumerate(doc["launch"]):
        if not isinstance(entry, dict) or len(entry) != 1:
            raise ConfigError(source, f"launch[{i}]", "each entry is one of 'arg' or 'node'")
        kind, body = next(iter(entry.items()))
        if kind == "arg":
            name = str(body.get("name", ""))
            if not name:
                raise ConfigError(source, f"launch[{i}].arg.name", "missing")
            if name in overrides:
                args[name] = str(overrides[name])
            elif "default" in body:
                args[name] = str(body["default"])
            else:
                raise ConfigError(source, f"launch[{i}].arg.{name}", "required argument not given")
        elif kind == "node":
            nodes.append(_load_node(body, args, dirname, f"{source}: launch[{i}].node"))
        else:
            raise ConfigError(source, f"launch[{i}]", f"unsupported entry {kind!r} (arg and node are)")
    unknown = set(overrides) - set(args)
    if unknown:
        raise ConfigError(source, ",".join(sorted(unknown)), "not a launch argument of this file")
    return nodes


def _load_node(body: Any, args: dict[str, str], dirname: Path, where: str) -> NodeLaunch:
    if not isinstance(body, dict):
        raise ConfigError(where, "node", "expected a mapping")
    for key in ("pkg", "exec", "name"):
        if not body.get(key):
            raise ConfigError(where, key, "missing")
    files: list[Path] = []
    params: dict[str, str] = {}
    for j, item in enumerate(body.get("param", []) or []):
        if "from" in item:
            f = Path(_substitute(str(item["from"]), args, dirname, where))
            if not f.is_file():
                raise ConfigError(where, f"param[{j}].from", f"parameter file {f} not found")
            files.append(f)
        elif "name" in item and "value" in item:
            params[str(item["name"])] = _substitute(str(item["value"]), args, dirname, where)
        else:
            raise ConfigError(where, f"param[{j}]", "expected {from: FILE} or {name: N, value: V}")
    on_exit = str(body.get("on_exit", "") or "")
    if on_exit not in ("", "shutdown"):
        raise ConfigError(where, "on_exit", f"only 'shutdown' is supported, got {on_exit!r}")
    return NodeLaunch(str(body["pkg"]), str(body["exec"]), str(body["name"]), tuple(files), params, on_exit)

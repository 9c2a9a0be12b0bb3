"""Reading a shipped-or-user YAML data file (robots, patterns) with one-line errors."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from mujoco_bridge.core.errors import ConfigError


def read_named_yaml(name_or_path: str | Path, directory: Path, kind: str) -> tuple[Any, str]:
    """(parsed YAML, source path). A bare name is ``directory/NAME.yaml``; anything else a path.

    A missing file, an unknown name or bad YAML is a ConfigError naming the file.
    """
    text = str(name_or_path)
    is_name = "/" not in text and "\\" not in text and not text.endswith((".yaml", ".yml"))
    path = directory / f"{text}.yaml" if is_name else Path(text)
    source = str(path)
    if is_name and not path.is_file():
        known = sorted(p.stem for p in directory.glob("*.yaml"))
        raise ConfigError(source, "<file>", f"no {kind} named {text!r} (known: {known})")
    return read_yaml(path), source


def read_yaml(path: Path) -> Any:
    """The parsed YAML of ``path``; ConfigError(path, "<file>" or "<yaml>", reason) on anything unreadable."""
    source = str(path)
    try:
        raw = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(source, "<file>", f"cannot read: {exc.strerror or exc}") from exc
    except UnicodeDecodeError as exc:
        raise ConfigError(source, "<file>", f"not UTF-8 text (byte {exc.start}: {exc.reason})") from exc
    try:
        return yaml.safe_load(raw)
    except yaml.YAMLError as exc:
        reason = " ".join(str(exc).split())  # one line, as ConfigError promises
        raise ConfigError(source, "<yaml>", f"not valid YAML: {reason}") from exc
    except (ValueError, OverflowError) as exc:  # PyYAML's constructors: a 2001-02-30 date, `!!float x`
        raise ConfigError(source, "<yaml>", f"not valid YAML: {' '.join(str(exc).split())}") from exc
    except RecursionError as exc:
        raise ConfigError(source, "<yaml>", "not valid YAML: nested too deeply") from exc

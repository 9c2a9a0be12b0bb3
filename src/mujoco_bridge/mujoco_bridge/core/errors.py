"""Errors raised at the edge, where user files and arguments are validated."""

from __future__ import annotations


class ConfigError(ValueError):
    """A robot, terrain, scenario or parameter file is missing or malformed.

    ``str(err)`` is one line naming the source (file or option) and the field,
    which the CLI prints before exiting with status 2.
    """

    def __init__(self, source: str, field: str, reason: str) -> None:
        self.source = source
        # A field is a file's key, which can be anything YAML allows (empty, several lines):
        # shown as repr then, so the message stays one line and FIELD is never blank.
        self.field = field if field.strip() and field.isprintable() else repr(field)
        self.reason = " ".join(reason.split())
        super().__init__(f"{source}: {self.field}: {self.reason}")

"""``tfs``'s last line of defence: an unexpected error is one line (exit 1), its traceback only
under ``--debug``."""

from __future__ import annotations

import argparse

import pytest

from mujoco_bridge.cli import main as cli_main


def _boom(_args: argparse.Namespace) -> int:
    raise RuntimeError("the disk caught fire")


@pytest.fixture
def boom_parser(monkeypatch: pytest.MonkeyPatch) -> None:
    real = cli_main.build_parser

    def build(only: str | None = None) -> argparse.ArgumentParser:
        parser = real(only)
        parse = parser.parse_args

        def parse_and_break(argv: list[str] | None = None) -> argparse.Namespace:
            args = parse(argv)
            args.func = _boom  # the command now fails unexpectedly
            return args

        parser.parse_args = parse_and_break  # type: ignore[method-assign,assignment]
        return parser

    monkeypatch.setattr(cli_main, "build_parser", build)


def test_an_unexpected_error_is_one_line_with_a_pointer_to_debug(boom_parser: None,
                                                                  capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main.main(["bag", "info", "nowhere"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "the disk caught fire" in err[0] and "RuntimeError" in err[0] and "--debug" in err[0]


def test_debug_shows_the_traceback(boom_parser: None) -> None:
    with pytest.raises(RuntimeError, match="disk caught fire"):
        cli_main.main(["--debug", "bag", "info", "nowhere"])

"""Bad input at the ``tfs`` entry point: one line naming what is wrong, exit 2, no traceback (#16)."""

from __future__ import annotations

from pathlib import Path

import pytest
from graph_harness import tfs

CASES = {  # the command, and what its one line must name
    "sweep zero step": (["sweep", "v0", "--from", "0.5", "--to", "0.6", "--step", "0", "--json", "{tmp}/s.json"],
                        "--step"),
    "sweep nan from": (["sweep", "v0", "--from", "nan", "--to", "0.6", "--step", "0.1", "--json", "{tmp}/s.json"],
                       "--from"),
    "optimize impossible step": (["optimize", "--robot", "nusbip", "--terrain", "flat", "--objective", "op1",
                                  "--step-length", "33", "--speed", "0.45", "--out", "{tmp}/p.yaml"],
                                 "--step-length"),
    "optimize unknown weights": (["optimize", "--robot", "nusbip", "--terrain", "flat", "--objective", "op1",
                                  "--weights", "op9", "--step-length", "0.33", "--speed", "0.45", "--gens", "1",
                                  "--pop", "4", "--out", "{tmp}/p.yaml"], "op9"),
    "walk nan v0": (["walk", "--v0", "nan", "--duration", "1", "--bag", "{tmp}/b"], "--v0"),
    "walk negative duration": (["walk", "--duration", "-5", "--bag", "{tmp}/b"], "--duration"),
    "walk heading gain above 1": (["walk", "--robot", "hoap1", "--pattern", "hoap1_damping", "--heading-gain", "2",
                                   "--duration", "1", "--bag", "{tmp}/b"], "--heading-gain"),
    "launch zero timeout": (["launch", "walk", "--timeout", "0"], "--timeout"),
    "render negative fps": (["render", "{tmp}/nobag", "--out", "{tmp}/r.mp4", "--fps", "-1"], "--fps"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_is_one_line_and_exit_2(tmp_path: Path, case: str) -> None:
    argv, names = CASES[case]
    run = tfs(*(a.format(tmp=tmp_path) for a in argv), timeout_s=120)
    assert run.returncode == 2, (run.returncode, run.stderr[-1500:])
    assert "Traceback" not in run.stderr
    last = run.stderr.strip().splitlines()[-1]
    assert "error" in last and names in last, last
    assert not (tmp_path / "b").exists(), "a refused run must not start"


@pytest.mark.parametrize("mode", ["inproc", "graph"])
def test_a_heading_gain_for_a_planar_robot_is_refused_before_anything_starts(tmp_path: Path, mode: str) -> None:
    run = tfs("walk", "--heading-gain", "0.5", "--mode", mode, "--duration", "1", "--bag", str(tmp_path / "b"))
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "planar" in run.stderr.strip().splitlines()[-1] and "--heading-gain" in run.stderr
    assert not (tmp_path / "b").exists()


def test_bag_recover_refuses_a_file_that_is_no_mcap(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    bag.mkdir()
    (bag / "bag.mcap").write_bytes(bytes(range(100)))
    run = tfs("bag", "recover", str(bag))
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "not an MCAP file" in run.stderr.strip().splitlines()[-1]

"""``tfs sweep slope`` never overwrites the shipped regression file unless asked (through ``tfs``)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
# One posture cell and one initial speed: two short searches.
TINY = ["--c-h=-0.1:-0.1:0.05", "--c-k=0.1:0.1:0.1", "--v0s", "0.8", "--duration", "2"]


def _status() -> str:
    return subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=all"],
                          capture_output=True, text=True, check=True).stdout


def test_without_out_the_repository_is_unchanged(tmp_path: Path) -> None:
    before = _status()
    r = subprocess.run([str(BIN / "tfs"), "sweep", "slope", "--from", "3", "--to", "5", "--step", "2", *TINY,
                        "--json", str(tmp_path / "s.json")], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "no regression fitted" in r.stdout  # 2 slopes: too few for a cubic, and nothing written
    assert (tmp_path / "s.json").is_file()
    assert _status() == before


def test_a_written_fit_needs_five_slopes_and_one_target(tmp_path: Path) -> None:
    out = tmp_path / "regression.yaml"
    for extra in (["--out", str(out)], ["--replace-shipped"]):
        r = subprocess.run([str(BIN / "tfs"), "sweep", "slope", "--from", "3", "--to", "5", "--step", "2", *TINY,
                            *extra, "--json", str(tmp_path / "s.json")], capture_output=True, text=True, timeout=60)
        assert r.returncode == 2 and "at least 5" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    r = subprocess.run([str(BIN / "tfs"), "sweep", "slope", "--from", "3", "--to", "11", "--step", "2", *TINY,
                        "--out", str(out), "--replace-shipped", "--json", str(tmp_path / "s.json")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "not both" in r.stderr
    assert not out.exists() and not (tmp_path / "s.json").exists()


def test_help_lists_only_what_works() -> None:
    def help_of(*cmd: str) -> str:
        return subprocess.run([str(BIN / "tfs"), *cmd, "--help"], capture_output=True, text=True, timeout=60).stdout

    assert "--mode" not in help_of("sweep")
    assert "--no-record" not in help_of("run") and "--no-record" in help_of("launch")
    assert "--c-h=-0.3" in help_of("posture").replace("\n", " ").replace("  ", "")

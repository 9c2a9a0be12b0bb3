"""``tfs posture`` with a step-length scale and a step-length target (through ``tfs``): the written
pattern walks the slope the cells walked, at the scale they walked with."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from tfs_pattern_gen.core.pattern_file import load_pattern

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
# x_sym_up10's cell alone, one initial speed, a short walk.
ONE_CELL = ["x_sym", "--slope", "10", "--step-scale", "1.2", "--c-h=-0.125:-0.125:0.025", "--c-k=0.3:0.3:0.1",
            "--v0s", "0.5", "--duration", "4", "--workers", "1"]


def test_the_written_pattern_carries_the_scale_the_slope_and_the_command(tmp_path: Path) -> None:
    out = tmp_path / "up.yaml"
    r = subprocess.run([str(BIN / "tfs"), "posture", *ONE_CELL, "--min-step-length", "0.2", "--out", str(out)],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 0, r.stdout + r.stderr
    pf = load_pattern(out)
    assert (pf.pattern.R_I, pf.pattern.R_II) == (1.2, 1.2)
    assert (pf.pattern.c_h, pf.pattern.c_k) == (-0.125, 0.3)
    assert pf.slope_rad == math.radians(10) and pf.meta["terrain"] == "slope:10"
    command = pf.meta["posture"]["command"]
    assert "--step-scale 1.2" in command and "--min-step-length 0.2" in command
    assert pf.meta["posture"]["step_length_m"] >= 0.2


def test_no_cell_stepping_long_enough_is_a_one_line_failure(tmp_path: Path) -> None:
    out = tmp_path / "up.yaml"
    r = subprocess.run([str(BIN / "tfs"), "posture", *ONE_CELL, "--min-step-length", "0.5", "--out", str(out)],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 1
    assert r.stderr.strip().splitlines()[-1].endswith("with steps of at least 0.5 m")
    assert not out.exists()


def test_a_new_stride_frequency_is_written_as_the_same_gait(tmp_path: Path) -> None:
    """--omega-h: the written file at 6 rad/s is x_sym changed online to 6 rad/s, joint for joint."""
    out = tmp_path / "fast.yaml"
    r = subprocess.run([str(BIN / "tfs"), "posture", "x_sym", "--slope", "0", "--omega-h", "6", "--step-scale", "1.3",
                        "--c-h=-0.025:-0.025:0.025", "--c-k=0.25:0.25:0.05", "--v0s", "0.5", "--duration", "3",
                        "--workers", "1", "--out", str(out)], capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 0, r.stdout + r.stderr
    written = load_pattern(out)
    assert written.pattern.omega_h_rad_s == 6.0 and "--omega-h 6" in written.meta["posture"]["command"]
    online = load_pattern("x_sym").pattern.with_changes(omega_h_rad_s=6.0, R_I=1.3, R_II=1.3, c_h=-0.025, c_k=0.25)
    phases = np.linspace(0.0, 1.0, 50, endpoint=False)
    a, b = written.pattern.at_phase(phases), online.at_phase(phases)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(x, y, atol=1e-12)
    assert written.pattern.chromosome[15] == load_pattern("x_sym").pattern.chromosome[15]  # planned c_h kept

#!/usr/bin/env python3
"""Regenerate the example figures in docs/ from a real (simulated) run.

Preferred run: ``tfs walk --pattern x_sym --v0 0.8 --duration 30 --mode inproc --bag ...``;
without that command, the same in-process episode through
tfs_controller.episode.run_episode; without that, a standing run. The bag
is analysed with ``tfs analyze`` code (plots + report.md into docs/) and a
frame strip is rendered when a headless GL backend exists.

Usage: .venv/bin/python scripts/make_docs_figures.py [--duration 30] [--keep-bag DIR]
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
BIN = Path(sys.executable).parent


def record_run(bag: Path, duration_s: float) -> str:
    """Record the best run available into ``bag``; returns how it was made."""
    walk = [str(BIN / "tfs"), "walk", "--pattern", "x_sym", "--v0", "0.8", "--duration", str(duration_s),
            "--mode", "inproc", "--bag", str(bag)]
    help_ok = subprocess.run([str(BIN / "tfs"), "walk", "--help"], capture_output=True).returncode == 0
    if help_ok:
        subprocess.run(walk, check=True, cwd=ROOT)
        return " ".join(["tfs", *walk[1:]])
    try:
        from mujoco_bridge.core.robot import load_robot
        from mujoco_bridge.core.terrain import parse_terrain
        from tfs_controller.episode import run_episode
        from tfs_pattern_gen.core.pattern_file import load_pattern
    except ImportError:
        from mujoco_bridge.analysis.synthetic import record_standing

        record_standing(bag, duration_s=min(duration_s, 5.0))
        return "standing controller (no walking episode available)"
    res = run_episode(load_robot("nusbip"), parse_terrain("flat"), load_pattern("x_sym").pattern, 0.8, duration_s,
                      bag_dir=bag)
    return f"run_episode(x_sym, v0=0.8, {duration_s:g} s): fell={res.fell}, touch-downs={res.touchdowns}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--keep-bag", type=Path, help="record into this directory and keep it")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="tfs_docs_"))
    bag = args.keep_bag or tmp / "walk"
    try:
        how = record_run(bag, args.duration)
        from mujoco_bridge.analysis.report import analyze, write_json

        DOCS.mkdir(exist_ok=True)
        # The README shows the last 4 s of the stick diagram: the whole 30 s run is 5 rows, a 1.7 MB PNG.
        res = analyze(bag, DOCS, window_s=(max(0.0, args.duration - 4.0), args.duration))
        write_json(DOCS / "summary.json", res.summary)
        report = DOCS / "report.md"
        report.write_text(report.read_text().replace(f"`{res.summary['bag']}`", "(temporary)")
                          + f"\nRun: {how}. Regenerate with `scripts/make_docs_figures.py`.\n")
        print(f"{how}\nwrote {len(res.plots)} plots, report.md and summary.json to {DOCS}")
        for note in res.notes:
            print(f"note: {note}")
        env = dict(os.environ)
        code = ("import argparse,sys; from mujoco_bridge.cli import render_cmd; p=argparse.ArgumentParser();"
                "render_cmd.register(p.add_subparsers()); a=p.parse_args(sys.argv[1:]); sys.exit(a.func(a))")
        video = tmp / "run.mp4"
        r = subprocess.run([sys.executable, "-c", code, "render", str(bag), "--out", str(video), "--fps", "10",
                            "--duration", "3"], env=env, capture_output=True, text=True)
        if r.returncode == 0:
            shutil.copy(tmp / "run_strip.png", DOCS / "frames.png")
            print("wrote frames.png")
        else:
            print(f"no frame strip: {r.stderr.strip()}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Walk what ``tfs fit`` made, as a user would: ``tfs walk`` from v0 - 0.15, v0, v0 + 0.15.

Usage: ``.venv/bin/python scripts/check_fit.py FIT.json [FIT.json ...]`` (the ``--json`` files of
``tfs fit``). Prints one line per robot: for each of the three v0, fell or not, the limit-cycle
period and the mean speed against the planned one (the README's "Bring your own robot" table).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

TFS = Path(sys.executable).parent / "tfs"


def walk(fit: dict, v0: float) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "walk.json"
        subprocess.run([str(TFS), "walk", "--robot", fit["robot_file"], "--pattern", fit["pattern_file"],
                        "--v0", f"{v0:.2f}", "--duration", "30", "--mode", "inproc", "--bag", str(Path(tmp) / "bag"),
                        "--json", str(out)], capture_output=True, check=False)
        return json.loads(out.read_text())


def main(paths: list[str]) -> int:
    bad = 0
    for path in paths:
        fit = json.loads(Path(path).read_text())
        if fit.get("v0_mps") is None:
            print(f"{path}: no v0 (the fit failed: {fit.get('reason')})")
            bad += 1
            continue
        cells = []
        for v0 in (fit["v0_mps"] - 0.15, fit["v0_mps"], fit["v0_mps"] + 0.15):
            s = walk(fit, v0)
            ratio = s["mean_speed_mps"] / fit["planned_speed_mps"]
            ok = not s["fell"] and s["limit_cycle_period_steps"] == 1 and abs(ratio - 1) <= 0.3
            bad += not ok
            cells.append(f"v0 {v0:.2f}: {'FELL' if s['fell'] else 'no fall'}, cycle {s['limit_cycle_period_steps']}, "
                         f"{s['mean_speed_mps']:.3f} m/s ({ratio:.2f} of planned)")
        print(f"{path}: " + "; ".join(cells))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

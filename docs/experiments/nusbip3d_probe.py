"""What the nusbip3d search scripts here share: the set-up from argv, the stdin settings, one
walk to its end, and the lateral asymmetry of the recorded (stance, lateral y) samples."""
import sys
from collections.abc import Iterator

import numpy as np

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import Episode
from tfs_pattern_gen.core.pattern_file import load_pattern


def setup(default_pattern: str, default_duration_s: float):
    """(robot, flat terrain, pattern file, duration) from argv: pattern, duration s."""
    pf = load_pattern(sys.argv[1] if len(sys.argv) > 1 else default_pattern)
    dur = float(sys.argv[2]) if len(sys.argv) > 2 else default_duration_s
    return load_robot("nusbip3d"), parse_terrain("flat"), pf, dur


def settings() -> Iterator[str]:
    """The stdin lines that hold a setting (blank lines and # comments skipped)."""
    for line in sys.stdin:
        if line.strip() and not line.startswith("#"):
            yield line


def walk(ep: Episode) -> str:
    """Run ``ep`` to its end; its steps and fall, as the scripts print them."""
    while ep.tick():
        pass
    ep.close()
    r = ep.result
    return f"steps {ep.ctrl.support.touchdowns:3d} fall {r.fall_time_s if r.fell else 'none'} {r.fall_reason or ''}"


def asymmetry(ys: list[tuple[int, float]]) -> float:
    """Mean lateral y with the right foot in stance minus with the left (nan without both)."""
    right = [y for s, y in ys if s == 1]
    left = [y for s, y in ys if s == 0]
    return float(np.mean(right) - np.mean(left)) if right and left else float("nan")

"""Run many damping configs of nusbip3d_op2 in one process (README: docs/experiments): one setting
per stdin line, `R_y phi k_d start_roll_rate start_hip_roll v0 heading_gain`; prints steps and the fall."""
import dataclasses
import sys
import time

import numpy as np

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import Episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_pattern_gen.core.frontal import DampingPattern
from tfs_pattern_gen.core.pattern_file import load_pattern


def run_setting(robot, terrain, pf, dur: float, values: list[float]) -> str:
    ry, phi, kd, rr, hr, v0, hg = values
    fr = dataclasses.replace(pf.frontal, damping=DampingPattern(ry, phi, kd))
    t0 = time.time()
    ys: list[tuple[int, float]] = []

    def hook(sim, s, ctrl):
        if ctrl.mode == "walk" and ctrl.support.touchdowns >= 2:
            ys.append((ctrl.stance, ctrl.lateral_y_m))

    ep = Episode(robot, terrain, pf.pattern, v0, dur, gains=None, frontal=fr, lateral=LateralStart(hr, rr),
                 tick_hook=hook, heading_gain=hg)
    while ep.tick():
        pass
    ep.close()
    r = ep.result
    # lateral asymmetry at the touch-downs: mean y right stance minus mean y left stance
    right = [y for s, y in ys if s == 1]
    left = [y for s, y in ys if s == 0]
    asym = (np.mean(right) - np.mean(left)) if right and left else float("nan")
    return (f"ry {ry:.4f} phi {phi:+.3f} kd {kd:6.0f} rr {rr:.3f} hr {hr:+.3f} v0 {v0:.2f} hg {hg:.1f} -> "
            f"steps {ep.ctrl.support.touchdowns:3d} fall {r.fall_time_s if r.fell else 'none'} "
            f"{r.fall_reason or ''} asym {asym:+.3f} ({time.time() - t0:.1f}s)")


def main() -> None:
    robot = load_robot("nusbip3d")
    pf = load_pattern(sys.argv[1] if len(sys.argv) > 1 else "nusbip3d_op2")
    dur = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0
    terrain = parse_terrain("flat")
    for line in sys.stdin:
        if line.strip() and not line.startswith("#"):
            print(run_setting(robot, terrain, pf, dur, [float(v) for v in line.split()]), flush=True)


if __name__ == "__main__":
    main()

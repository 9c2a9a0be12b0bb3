"""Run many damping configs (with eq 7.3's spring k_p, beyond the thesis) of a nusbip3d pattern in
one process (README: docs/experiments): one setting per stdin line,
`R_y phi k_d k_p start_roll_rate [v0]`; prints steps, the fall, the touch-down asymmetry and how
often the ankle roll hit its budget. argv: pattern (default nusbip3d_damping), duration s (60)."""
import dataclasses
import time

import numpy as np
from nusbip3d_probe import asymmetry, settings, setup, walk

from tfs_controller.episode import Episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_pattern_gen.core.frontal import DampingPattern


def run_setting(robot, terrain, pf, dur: float, line: str) -> str:
    vals = [float(v) for v in line.split()]
    ry, phi, kd, kp, rr = vals[:5]
    v0 = vals[5] if len(vals) > 5 else 0.8
    fr = dataclasses.replace(pf.frontal, damping=DampingPattern(ry, phi, kd, kp))
    t0 = time.time()
    ys: list[tuple[int, float]] = []
    clip = [0, 0]
    last = [-1]

    def hook(sim, s, ctrl):
        if ctrl.mode != "walk":
            return
        n = ctrl.support.touchdowns
        if n != last[0] and n >= 2:
            ys.append((ctrl.stance, ctrl.lateral_y_m))
        last[0] = n
        b = ctrl.ankle_roll_budget_nm
        if b is not None:
            clip[1] += 1
            clip[0] += abs(ctrl.damping_torque_nm) >= b

    ep = Episode(robot, terrain, pf.pattern, v0, dur, gains=None, frontal=fr, lateral=LateralStart(0.0, rr),
                 tick_hook=hook)
    outcome = walk(ep)
    sd = np.std([y for _, y in ys]) if ys else float("nan")
    return (f"{line.strip()} | v0 {v0:.2f} -> {outcome} "
            f"asym {asymmetry(ys):+.4f} sd_y0 {sd:.4f} clip {clip[0] / max(clip[1], 1):.2f} ({time.time() - t0:.1f}s)")


def main() -> None:
    robot, terrain, pf, dur = setup("nusbip3d_damping", 60.0)
    for line in settings():
        print(run_setting(robot, terrain, pf, dur, line), flush=True)


if __name__ == "__main__":
    main()

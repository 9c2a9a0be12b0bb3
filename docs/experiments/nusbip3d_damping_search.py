"""Run many damping configs of nusbip3d_op2 in one process (README: docs/experiments): one setting
per stdin line, `R_y phi k_d start_roll_rate start_hip_roll v0 heading_gain`; prints steps and the fall."""
import dataclasses
import time

from nusbip3d_probe import asymmetry, settings, setup, walk

from tfs_controller.episode import Episode
from tfs_controller.initial_state_3d import LateralStart
from tfs_pattern_gen.core.frontal import DampingPattern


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
    outcome = walk(ep)
    return (f"ry {ry:.4f} phi {phi:+.3f} kd {kd:6.0f} rr {rr:.3f} hr {hr:+.3f} v0 {v0:.2f} hg {hg:.1f} -> "
            f"{outcome} asym {asymmetry(ys):+.3f} ({time.time() - t0:.1f}s)")


def main() -> None:
    robot, terrain, pf, dur = setup("nusbip3d_op2", 30.0)
    for line in settings():
        print(run_setting(robot, terrain, pf, dur, [float(v) for v in line.split()]), flush=True)


if __name__ == "__main__":
    main()

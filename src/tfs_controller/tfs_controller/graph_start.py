"""Start state of a walking graph run: what the bridge needs to begin as an episode does."""

from __future__ import annotations

from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.scenario import Scenario
from mujoco_bridge.core.terrain import parse_terrain
from tfs_controller.episode import start_state
from tfs_controller.initial_state_3d import LateralStart
from tfs_pattern_gen.core.pattern_file import load_pattern


def _yaml_list(values: object) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"  # type: ignore[attr-defined]


def start_args(sc: Scenario) -> dict[str, str]:
    """Launch arguments ``initial_qpos`` / ``initial_qvel``: a right touch-down at ``v0_mps`` in the
    pattern's posture, computed exactly as ``run_episode`` does, so graph and in-process runs start alike."""
    if sc.v0_mps is None:
        return {}
    pf = load_pattern(sc.pattern or "x_sym")
    lateral = None if sc.lateral is None else LateralStart(*sc.lateral)
    qpos, qvel = start_state(load_robot(sc.robot), parse_terrain(sc.terrain), pf.pattern, sc.v0_mps,
                             pf.slope_rad, lateral)
    return {"initial_qpos": _yaml_list(qpos), "initial_qvel": _yaml_list(qvel)}

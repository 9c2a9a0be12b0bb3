"""Parameters of /tfs_controller (standing mode for now)."""

from __future__ import annotations

from mujoco_bridge.core.param_spec import ParamSpec

_GAIN_NOTE = "; 0 = derived from the robot file's masses and lengths"

CONTROLLER_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("robot", "nusbip", "robot name (shipped) or path to a robot YAML", read_only=True),
    *(
        ParamSpec(f"kp_{j}_nm_rad", 0.0, f"standing {j} stiffness{_GAIN_NOTE}", "N m/rad", 0.0, 1e5)
        for j in ("hip", "knee", "ankle")
    ),
    *(
        ParamSpec(f"kd_{j}_nm_s_rad", 0.0, f"standing {j} damping{_GAIN_NOTE}", "N m s/rad", 0.0, 1e4)
        for j in ("hip", "knee", "ankle")
    ),
    ParamSpec("kp_pitch_nm_rad", 0.0, f"trunk pitch stiffness through the hips{_GAIN_NOTE}", "N m/rad", 0.0, 1e5),
    ParamSpec("kd_pitch_nm_s_rad", 0.0, f"trunk pitch damping through the hips{_GAIN_NOTE}", "N m s/rad", 0.0, 1e4),
)

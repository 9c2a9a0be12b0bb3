"""Parameters of /tfs_controller. Gain defaults are set per robot when the node starts."""

from __future__ import annotations

from dataclasses import fields

from mujoco_bridge.core.param_spec import ParamSpec
from tfs_controller.core.gains import WalkingGains
from tfs_controller.core.walking3d import HEADING_GAIN_MAX

CONTROLLER_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("robot", "nusbip", "robot name (shipped) or path to a robot YAML", read_only=True),
    ParamSpec("mode", "stand", "stand: hold the standing posture; walk: follow /tfs_pattern from a right "
              "touch-down (answers no tick before the pattern has arrived)", choices=("stand", "walk"),
              read_only=True),
    ParamSpec("decision_wait_s", 0.0, "walking, 3D or with stride_sensing: wall time to hold the tick after a "
              "touch-down for the step's /tfs_pattern (a learner's decision), as an in-process agent acts at the "
              "touch-down tick (0: no wait)", "s", 0.0, 5.0),
    ParamSpec("supervisor_wait_s", 0.0, "walking: wall time to hold the tick after a gait event for /tfs_supervisor's "
              "decision (its acknowledgement on /tfs_supervisor/decision, and the /tfs_pattern of an accepted "
              "change), as an in-process supervisor acts at the event's tick (0: no wait)", "s", 0.0, 5.0),
    ParamSpec("stride_sensing", False, "planar: also read the ankle force/torque sensors, estimate the push force and "
              "record each step's constraints (core.stride_sensing), put on each touch-down's /gait_events for "
              "/tfs_stride_agent (thesis 5.1.1)", read_only=True),
    ParamSpec("push_stiffness", False, "planar, with stride_sensing: the stance knee's kp and kd raised while the "
              "push-force observer senses a push (core.push_stiffness, config/push_stiffness.yaml; beyond the thesis)",
              read_only=True),
    ParamSpec("push_posture", "", "planar, with stride_sensing: each sensed push walked as its equivalent slope's "
              "posture, from this basic pattern's slope regressions (core.push_posture, config/push_posture.yaml; "
              "beyond the thesis); empty: off", read_only=True),
    ParamSpec("heading_gain", 0.0, "3D: swing hip yaw per rad of heading error (IMU yaw against the first walking "
              "tick's), so steps turn back to the start heading (0: eq 6.7, hip yaws held at 0; planar robots: 0 only)",
              "rad/rad", 0.0, HEADING_GAIN_MAX),
)

# eqs 4.3 (stance) and 4.4 (swing); default: the robot file's gains, else the gain rule.
GAIN_PARAMS: tuple[ParamSpec, ...] = tuple(
    ParamSpec(
        f.name, 0.0, f"walking gain {f.name.rsplit('_k', 1)[0].replace('_', ' ')} "
        f"({'stiffness' if '_kp_' in f.name else 'damping'})",
        "N m/rad" if f.name.endswith("_nm_rad") else "N m s/rad", 0.0, 1e5,
    )
    for f in fields(WalkingGains)
)

"""/tfs_supervisor: high-level motion adjustment at gait events (message plumbing only).

Gait events come from the controller on /gait_events (a few per step). The
decisions of ``tfs_controller.core.supervisor.Supervisor`` (the object an
in-process episode asks too) become parameter changes of /tfs_pattern_gen,
sent through its standard set_parameters_atomically service (one decision,
one /tfs_pattern message): the services a user's ``tfs param set`` reaches.
Changes made by others arrive on /tfs_pattern and keep the supervisor's
pattern in step.

The two decisions that are no pattern parameters travel too: a new swing-sole
slope (5.3) as /tfs_pattern_gen's ``slope_rad``, in the same atomic call; the
stance phase shift (5.2.1) on ``/tfs_controller/phase_shift_s``
(std_msgs/Float64, s), published once, right after the decision; the
controller holds it until the pattern change it goes with arrives and then
re-synchronises its stance phase (``WalkingController.shift_stance_phase``).

Every event it reads is acknowledged on ``/tfs_supervisor/decision`` (std_msgs/Header: the
event's stamp; ``frame_id`` "change", or "change_shift" when a phase shift goes with it, once its
change was accepted, else "none"), so a controller
with ``supervisor_wait_s`` holds the tick after the event until the decision is in, as an
in-process episode applies it at the event's tick (``core.decision_gate``).
"""

from __future__ import annotations

import sys
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Float64MultiArray, Header

from mujoco_bridge.core.param_spec import ParamSpec
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.diagnostics import status_array
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.ros_params import declare_params
from mujoco_bridge.state_msgs import RELIABLE_QOS
from tfs_controller import gait_event_msg
from tfs_controller.controller_node import DECISION_TOPIC, PHASE_SHIFT_TOPIC
from tfs_controller.episode import make_supervisor
from tfs_controller.parameter_sender import ParameterSender
from tfs_pattern_gen.core.pattern_file import load_pattern
from tfs_pattern_gen.core.pattern_msg import pattern_from_array

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
PATTERN_NODE = "/tfs_pattern_gen"

SUPERVISOR_NODE_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("robot", "nusbip", "robot name (shipped) or path to a robot YAML", read_only=True),
    ParamSpec("pattern", "x_sym", "the basic pattern (its slope regressions)", read_only=True),
    ParamSpec("step_scale", 0.0, "step-length method 1: requested R_I = R_II (0: none)", "", 0.0, 2.0),
    ParamSpec("step_scale_at", "midstance", "when method 1 applies a scale", choices=("midstance", "touchdown")),
    ParamSpec("step_length_m", 0.0, "step-length method 2: S0 for fixed_steps steps (0: off)", "m", 0.0, 1.0),
    ParamSpec("fixed_steps", 5, "method 2: number of constrained steps", "steps", 1, 50),
    ParamSpec("phase_shift", True, "stance phase-shift function with R and c changes (5.2.1)"),
    ParamSpec("slope_adaptation", True, "c_h, c_k from the sensed slope (5.3)"),
)


class SupervisorNode(Node):
    def __init__(self) -> None:
        super().__init__("tfs_supervisor")
        p = declare_params(self, SUPERVISOR_NODE_PARAMS, self._on_params)
        pf = load_pattern(p["pattern"])
        self.supervisor = make_supervisor(load_robot(p["robot"]), pf.pattern, pf.slope_rad, pf.name)
        for name in ("step_scale_at", "fixed_steps", "phase_shift", "slope_adaptation"):
            self.supervisor.set(name, p[name])
        self.sender = ParameterSender(self, PATTERN_NODE)  # held until discovered; refusals counted
        self.decisions = 0
        self.phase_shifts = 0
        self.events = gait_event_msg.EventReader(self.get_logger())  # malformed: dropped, counted, logged
        self.rejected_patterns = 0  # malformed /tfs_pattern: dropped, counted, logged
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", RELIABLE_QOS)
        self.create_timer(1.0, self._publish_diagnostics)
        self.pub_shift = self.create_publisher(Float64, PHASE_SHIFT_TOPIC, RELIABLE_QOS)
        self.pub_decision = self.create_publisher(Header, DECISION_TOPIC, RELIABLE_QOS)
        self.create_subscription(JointState, "/gait_events", self._on_event, RELIABLE_QOS)
        self.create_subscription(Float64MultiArray, "/tfs_pattern", self._on_pattern, LATCHED)

    def _on_params(self, changes: dict[str, Any]) -> None:
        for name, value in changes.items():
            if name == "step_scale" and value == 0.0:
                continue  # "none": nothing to request
            if name in ("robot", "pattern"):
                continue
            self.supervisor.set(name, value)

    def _on_pattern(self, msg: Float64MultiArray) -> None:
        try:
            pattern, _slope = pattern_from_array(msg.data)
        except ValueError as err:
            self.rejected_patterns += 1
            self.get_logger().warning(f"/tfs_pattern dropped: {err}")
            return
        self.supervisor.observe({"omega_h_rad_s": pattern.omega_h_rad_s, "R_I": pattern.R_I, "R_II": pattern.R_II,
                                 "c_h_rad": float(pattern.effective_chromosome()[15]),
                                 "c_k_rad": float(pattern.effective_chromosome()[16])})

    @property
    def rejected_events(self) -> int:
        return self.events.rejected

    def _on_event(self, msg: JointState) -> None:
        event = self.events.read(msg)
        if event is None:
            return
        slope_before = self.supervisor.slope_rad
        handler = self.supervisor.on_touchdown if event.kind == "touchdown" else self.supervisor.on_midstance
        changes = dict(handler(event))
        if self.supervisor.slope_rad != slope_before:
            changes["slope_rad"] = self.supervisor.slope_rad
        self.decisions += bool(changes)
        stamp = msg.header.stamp
        if changes and not self.sender.client.services_are_ready() and self.sender.seen:
            self.sender.send(changes)  # the pattern generator has gone: refused, and no shift without its change
            self._acknowledge(stamp, False)
            return
        shift = self.supervisor.phase_shift_s if changes else None  # a shift goes with its change
        if shift is not None:
            # Before the change: the controller holds it until that change arrives and moves it on
            # by the sim time that passed (controller_node._apply_pending_shift).
            self.phase_shifts += 1
            self.pub_shift.publish(Float64(data=float(shift)))
        if changes:
            self.sender.send(changes, lambda accepted: self._acknowledge(stamp, accepted, shift is not None))
        else:
            self._acknowledge(stamp, False)

    def _acknowledge(self, stamp: Any, changed: bool, shift: bool = False) -> None:
        kind = ("change_shift" if shift else "change") if changed else "none"
        self.pub_decision.publish(Header(stamp=stamp, frame_id=kind))

    def _publish_diagnostics(self) -> None:
        values = {"decisions": self.decisions, "refused_changes": self.sender.refused,
                  "phase_shifts": self.phase_shifts, "rejected_events": self.rejected_events,
                  "rejected_patterns": self.rejected_patterns}
        warn = bool(self.rejected_events or self.rejected_patterns)
        self.pub_diag.publish(status_array(self, "tfs_supervisor: decisions", values, warn=warn))


def main(argv: list[str] | None = None) -> int:
    # No hot path: a few events a step, each answered at once from the executor (hot_path.py).
    return run_node("tfs_supervisor", SupervisorNode, lambda n: [], argv=argv)


if __name__ == "__main__":
    sys.exit(main())

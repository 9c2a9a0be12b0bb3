"""/tfs_controller: answers each state tick with joint efforts (message plumbing only).

The control law is ``tfs_controller.core.walking.WalkingController``, the same
object an in-process episode steps (``tfs_controller.episode.make_controller``).
It sees only /joint_states, /imu and /foot_contacts, plus the pattern that
/tfs_pattern_gen publishes on /tfs_pattern (parameters, latched); a pattern
change applies from the next tick with the gait phase kept.

With ``stride_sensing`` (planar) it also takes /left_ankle_ft and /right_ankle_ft as parts of the
tick and runs ``core.stride_sensing.StrideSensing`` after each command: each touch-down's
/gait_events carries the stride agent's sensed state (5.1.1), and a touch-down holds the next
tick for the agent's pattern as a 3D one does for the balance agent's (``decision_wait_s``).

/tfs_supervisor's stance phase shift arrives on /tfs_controller/phase_shift_s
(std_msgs/Float64, s): the phase is re-synchronised to the stance leg's planned
touch-down plus the shift (``WalkingController.shift_stance_phase``, as in-process
episodes); a non-finite shift or one longer than a gait cycle is dropped, counted
and logged.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from numpy.typing import NDArray
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64, Float64MultiArray, Header

from mujoco_bridge.cdr_reader import LearnedLayout
from mujoco_bridge.core.robot import CONTACT_POINTS, FEET, load_robot
from mujoco_bridge.core.sim import CONTACT_THRESHOLD_N
from mujoco_bridge.listened import Listened
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.recorder_node import Recorder
from mujoco_bridge.ros_params import declare_params
from mujoco_bridge.state_cdr import JointStateCdr
from mujoco_bridge.state_msgs import (
    ANKLE_FT,
    FOOT_CONTACTS,
    IMU,
    JOINT_COMMANDS,
    JOINT_STATES,
    REFERENCE,
    RELIABLE_QOS,
    stamp_ns,
)
from tfs_controller import gait_event_msg
from tfs_controller.controller_params import CONTROLLER_PARAMS, GAIN_PARAMS
from tfs_controller.core.decision_gate import DecisionGate
from tfs_controller.core.gains import WalkingGains, gains_for_robot
from tfs_controller.core.imu import roll_from_quaternion
from tfs_controller.core.push_posture import push_posture_for
from tfs_controller.core.push_stiffness import PushStiffness
from tfs_controller.core.sensor_check import SensorValidator
from tfs_controller.core.step_length import LegGeometry
from tfs_controller.core.stride_sensing import StrideSensing
from tfs_controller.core.supervisor import GaitEvent, GaitEventDetector
from tfs_controller.core.support import FOOT_SWITCHES
from tfs_controller.core.tick_sync import TickSync
from tfs_controller.core.walking import WalkingController
from tfs_controller.core.walking3d import WalkingController3D
from tfs_controller.episode import make_controller
from tfs_pattern_gen.core.frontal import FrontalPattern
from tfs_pattern_gen.core.pattern_file import load_pattern
from tfs_pattern_gen.core.pattern_msg import frontal_from_array, pattern_from_array

PHASE_SHIFT_TOPIC = "/tfs_controller/phase_shift_s"
DECISION_TOPIC = "/tfs_supervisor/decision"  # the supervisor's acknowledgement of each gait event
PENDING_SHIFT_TIMEOUT_NS = 200_000_000  # a shift whose pattern change has not come in 0.2 s is dropped
DIRECT_TOPICS = (JOINT_COMMANDS, REFERENCE)  # what a composed recorder takes from this node by call
SENSOR_TOPICS = {"joints": JOINT_STATES, "imu": IMU, "contacts": FOOT_CONTACTS,  # a tick's parts
                 **{f"{f}_ft": ANKLE_FT[f] for f in FEET}}  # the last two with stride_sensing only
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class ControllerNode(Node):
    def __init__(self, composed: bool = False, **node_kwargs: Any) -> None:
        """``composed``: in the bridge's process, ticked by ``direct_tick`` (composed_node), with no
        state subscriptions of its own; ``node_kwargs`` go to rclpy's Node (its cli_args)."""
        super().__init__("tfs_controller", **node_kwargs)
        p = declare_params(self, CONTROLLER_PARAMS, self._on_params)
        self.robot = load_robot(p["robot"])
        derived = gains_for_robot(self.robot).to_dict()
        specs = tuple(dataclasses.replace(s, default=derived[s.name]) for s in GAIN_PARAMS)
        self.gains = WalkingGains.from_mapping(declare_params(self, specs, self._on_gains))
        self.walking = p["mode"] == "walk"
        if p["stride_sensing"] and self.robot.is_3d:
            raise ValueError(f"stride_sensing: robot {self.robot.name} is 3D; the stride agent's sensing is planar")
        self.stride = StrideSensing(self.robot) if p["stride_sensing"] else None
        if p["push_stiffness"] and self.stride is None:
            raise ValueError("push_stiffness: needs stride_sensing (the push-force observer runs there)")
        self.stiffness = PushStiffness() if p["push_stiffness"] else None
        if p["push_posture"] and self.stride is None:
            raise ValueError("push_posture: needs stride_sensing (the push-force observer runs there)")
        self.posture = push_posture_for(self.robot, p["push_posture"]) if p["push_posture"] else None
        # After a gait event: the next tick held for its decisions (a learner's, the supervisor's).
        self.gate = DecisionGate(float(p["decision_wait_s"]), float(p["supervisor_wait_s"]))
        self._held_tick: tuple[Any, ...] | None = None
        # Until /tfs_pattern arrives (walk mode) the controller stands on x_sym's table; it
        # answers no tick meanwhile, so the lockstep bridge waits instead of starting to stand.
        # (a 3D robot stands with a level hip-roll reference until its pattern comes)
        still = FrontalPattern((0.0,)) if self.robot.is_3d else None
        self.controller: WalkingController = make_controller(self.robot, load_pattern("x_sym").pattern, self.gains,
                                                             frontal=still, heading_gain=p["heading_gain"])
        self.controller.stand()
        self.have_pattern = False
        self.dt = 0.001
        self._last_stamp = -1
        self.ticks = 0
        parts = ("joints", "imu", "contacts") + (() if self.stride is None else tuple(f"{f}_ft" for f in FEET))
        self.sync = TickSync(parts)
        joint_names = list(self.robot.joint_names)
        self.sensors = SensorValidator(joint_names, CONTACT_POINTS)
        self.rejected_patterns = 0
        self.recorder: Recorder | None = None  # attach_recorder
        self.block: Any = None  # the composed recorder's BlockRecorder, when it records by blocks
        self.pub_cmd = self.create_publisher(JointState, JOINT_COMMANDS.name, JOINT_COMMANDS.qos)
        self.pub_ref = self.create_publisher(JointState, REFERENCE.name, REFERENCE.qos)
        # Sent only while subscribed (listened.py): the reference always, the command when composed
        # (the bridge takes it by call; separate, the bridge's subscription is the lockstep).
        lazy = {REFERENCE.name: self.pub_ref} | ({JOINT_COMMANDS.name: self.pub_cmd} if composed else {})
        self.listened = Listened(lazy)
        self.composed = composed
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", RELIABLE_QOS)
        # Raw: a payload shaped like the last fully checked one is read in place (cdr_reader).
        self.layouts = {
            "joints": LearnedLayout(JOINT_STATES.type_name, ("position", "velocity")),
            "imu": LearnedLayout(IMU.type_name, ("orientation", "angular_velocity")),
            "contacts": LearnedLayout(FOOT_CONTACTS.type_name, ("position",)),
            **{f"{f}_ft": LearnedLayout(ANKLE_FT[f].type_name, ("force",)) for f in FEET},
        }
        # Stride sensing reads the joint torques too (the bridge's /joint_states effort, as in process).
        if self.stride is not None:
            self.layouts["joints"] = LearnedLayout(JOINT_STATES.type_name, ("position", "velocity", "effort"))
        # /joint_states last: the bridge publishes it after the tick's other sensor topics.
        ankle = [] if composed or self.stride is None else [
            self.create_subscription(WrenchStamped, ANKLE_FT[f].name, self._raw_reader(f"{f}_ft"),
                                     ANKLE_FT[f].qos, raw=True) for f in FEET]
        self.hot_subscriptions = [] if composed else [*ankle,
            self.create_subscription(Imu, IMU.name, lambda m: self._on_raw("imu", m), IMU.qos, raw=True),
            self.create_subscription(JointState, FOOT_CONTACTS.name, lambda m: self._on_raw("contacts", m),
                                     FOOT_CONTACTS.qos, raw=True),
            self.create_subscription(JointState, JOINT_STATES.name, lambda m: self._on_raw("joints", m),
                                     JOINT_STATES.qos, raw=True),
        ]
        self.cmd_cdr = JointStateCdr(joint_names, ("effort",))
        self.ref_cdr = JointStateCdr(joint_names, ("position", "velocity"))
        pattern_sub = self.create_subscription(Float64MultiArray, "/tfs_pattern", self._on_pattern, LATCHED)
        self.phase_shifts = 0
        self.dropped_phase_shifts = 0
        self.superseded_phase_shifts = 0  # a touch-down came before the shift's pattern change
        # A phase shift waits for the pattern change it belongs to (it arrives first, straight from
        # the supervisor; the change comes through /tfs_pattern_gen a few ms later): (shift, stamp, stance).
        self._pending_shift: tuple[float, int, int] | None = None
        # What a tick held after a gait event waits for: taken as it comes, not at housekeeping.
        self.decision_subscriptions = [
            pattern_sub,
            self.create_subscription(Float64, PHASE_SHIFT_TOPIC, self._on_phase_shift, RELIABLE_QOS),
            self.create_subscription(Header, DECISION_TOPIC, self._on_decision, RELIABLE_QOS),
        ]
        # Gait events for the supervisor: a few messages per step instead of its own 1 kHz subscriptions.
        self.detector = GaitEventDetector(LegGeometry(self.robot.thigh.length_m, self.robot.shank.length_m),
                                          self.robot.trunk.com_offset_m)
        self.pub_events = self.create_publisher(JointState, "/gait_events", RELIABLE_QOS)
        self.create_timer(1.0, self._publish_diagnostics)

    def _on_params(self, changes: dict[str, Any]) -> None:
        if "heading_gain" in changes:  # in range (its ParamSpec); a ValueError refuses it, the old value kept
            gain = float(changes["heading_gain"])
            if isinstance(self.controller, WalkingController3D):
                self.controller.heading_gain = gain
            elif gain != 0.0:
                raise ValueError(f"heading_gain: robot {self.robot.name} is planar (no hip yaw joints); only 0")
        if "decision_wait_s" in changes:
            self.gate.learner_wait_s = float(changes["decision_wait_s"])
        if "supervisor_wait_s" in changes:
            self.gate.supervisor_wait_s = float(changes["supervisor_wait_s"])

    def _awaiting_decision(self) -> bool:
        """Whether the last gait event's decisions are still awaited (core.decision_gate)."""
        counts = self.gate.counts
        before = (counts.learner_timeouts, counts.supervisor_timeouts)
        holding = self.gate.holding(time.monotonic())
        if counts.learner_timeouts != before[0]:  # none came: the tick goes on with the pattern it has
            self.get_logger().warning(f"no /tfs_pattern within decision_wait_s {self.gate.learner_wait_s:g} s of the "
                                      "touch-down: the step goes on without a decision, and the next touch-downs "
                                      "wait for none until a pattern comes again (the agent may have gone)")
        if counts.supervisor_timeouts != before[1]:
            self.get_logger().warning(f"no {DECISION_TOPIC} within supervisor_wait_s {self.gate.supervisor_wait_s:g} s "
                                      "of the gait event: the tick goes on with the pattern it has, and the next "
                                      "events wait for none until the supervisor is heard from again")
        return holding

    def _on_decision(self, msg: Header) -> None:
        """The supervisor's acknowledgement of a gait event: a tick held for it may go on."""
        changed = msg.frame_id in ("change", "change_shift")
        self.gate.on_ack(stamp_ns(msg.stamp), changed, msg.frame_id == "change_shift")
        if not changed and self._pending_shift is not None:
            self._drop_pending_shift("its change was not accepted")
        self._serve_held_tick()

    @property
    def holding_tick(self) -> bool:
        """Whether a tick is held for a gait event's decisions."""
        return self._held_tick is not None

    def _serve_held_tick(self) -> None:
        if self._held_tick is not None and not self._awaiting_decision():
            # Everything awaited is in: a shift that came after its change applies now, before the tick.
            self._apply_pending_shift()
            held, self._held_tick = self._held_tick, None
            self._control(*held)

    def _on_gains(self, changes: dict[str, Any]) -> None:
        self.gains = WalkingGains.from_mapping(changes, self.gains)
        self.controller.set_gains(self.gains if self.stiffness is None else self.stiffness.applied(self.gains))

    def _on_pattern(self, msg: Float64MultiArray) -> None:
        try:
            pattern, slope = pattern_from_array(msg.data)
            frontal = frontal_from_array(msg.data)
            if (frontal is None) == self.robot.is_3d:
                kind = "planar" if frontal is None else "3D"
                raise ValueError(f"a {kind} pattern for {'3D' if self.robot.is_3d else 'planar'} robot "
                                 f"{self.robot.name}")
        except ValueError as err:
            self.rejected_patterns += 1
            self.get_logger().error(f"/tfs_pattern dropped: {err}")
            return
        first = not self.have_pattern
        if self.posture is not None and self.posture.offsets is not None:  # the reflex stays on top
            pattern = pattern.with_changes(c_h=self.posture.offsets[0], c_k=self.posture.offsets[1])
        self.controller.set_pattern(pattern, slope)
        if isinstance(self.controller, WalkingController3D) and frontal is not None:
            self.controller.set_frontal(frontal)
        self.have_pattern = True
        self._apply_pending_shift()
        self.gate.on_pattern()
        self._serve_held_tick()  # the step's decision came: the tick held for it goes on
        if first and self.walking:
            self.controller.walk()  # the start state is a right touch-down (tfs walk, scenarios)
        self.get_logger().info(f"pattern: omega_h {pattern.omega_h_rad_s:.3f} rad/s, R_I {pattern.R_I:g}, "
                               f"R_II {pattern.R_II:g}")

    def _on_phase_shift(self, msg: Float64) -> None:
        if not math.isfinite(msg.data):
            self.dropped_phase_shifts += 1
            self.get_logger().warning(f"{PHASE_SHIFT_TOPIC} dropped: {msg.data} is not finite")
            return
        self._pending_shift = (float(msg.data), max(self._last_stamp, 0), self.controller.stance)
        self.gate.on_shift()
        self._serve_held_tick()

    def _drop_pending_shift(self, why: str) -> None:
        """A shift re-synchronises the phase for its change: without the change it would only
        upset the step."""
        self._pending_shift = None
        self.dropped_phase_shifts += 1
        self.get_logger().warning(f"{PHASE_SHIFT_TOPIC} dropped: {why}")

    def _apply_pending_shift(self) -> None:
        """The shift with its pattern change, advanced by the sim time since it was decided.

        In-process both apply at the deciding tick; here the change arrives later, and the
        shift (a time since the stance touch-down) is moved on by the time that passed. A
        touch-down in between voids it (it was for the stance that ended).
        """
        if self._pending_shift is None:
            return
        shift, stamp, stance = self._pending_shift
        self._pending_shift = None
        if stance != self.controller.stance:
            self.superseded_phase_shifts += 1  # the touch-down re-synchronised the phase already
            return
        try:
            self.controller.shift_stance_phase(shift + max(self._last_stamp - stamp, 0) / 1e9)
        except ValueError as err:
            self.dropped_phase_shifts += 1
            self.get_logger().warning(f"{PHASE_SHIFT_TOPIC} dropped: {err}")
            return
        self.phase_shifts += 1

    def _valid(self, kind: str, msg: Any) -> bool:
        """A malformed sensor message is dropped and counted (core.sensor_check): the tick waits."""
        if kind == "joints":
            efforts = () if self.stride is None else (msg.effort,)  # stride sensing reads the torques
            return self.sensors.joints(msg.name, msg.position, msg.velocity, *efforts)
        if kind.endswith("_ft"):
            f = msg.wrench.force
            return self.sensors.finite(kind, ((f.x, f.y, f.z),))
        if kind == "imu":
            q, w = msg.orientation, msg.angular_velocity
            return self.sensors.imu((q.x, q.y, q.z, q.w), (w.x, w.y, w.z))
        return self.sensors.contacts(msg.name, msg.position)

    def _raw_reader(self, kind: str) -> Any:
        return lambda raw: self._on_raw(kind, raw)

    def _on_raw(self, kind: str, raw: Any) -> None:
        """One sensor payload (bytes): read in place if shaped like the last accepted one, else in full."""
        values: tuple[Any, ...]
        fast = self.layouts[kind].read(raw)
        if fast is not None:
            stamp, values = fast
            if kind == "imu":
                values = (tuple(values[0].tolist()), tuple(values[1].tolist()))
                ok = self.sensors.imu(*values)
            else:
                ok = self.sensors.finite(kind, values)  # names and lengths are the learned ones
            if ok:
                self._on_part(kind, stamp, values)
            return
        msg = deserialize_message(raw, SENSOR_TOPICS[kind].msg_type)
        if not self._valid(kind, msg):
            return
        self.layouts[kind].learn(raw)
        if kind == "joints":
            values = (np.asarray(msg.position), np.asarray(msg.velocity))
            if self.stride is not None:
                values += (np.asarray(msg.effort),)
        elif kind.endswith("_ft"):
            f = msg.wrench.force
            values = (np.array([f.x, f.y, f.z]),)
        elif kind == "imu":
            q, w = msg.orientation, msg.angular_velocity
            values = ((q.x, q.y, q.z, q.w), (w.x, w.y, w.z))
        else:
            values = (np.asarray(msg.position),)
        self._on_part(kind, stamp_ns(msg.header.stamp), values)

    def _on_part(self, kind: str, stamp: int, values: tuple[Any, ...]) -> None:
        parts = self.sync.put(kind, stamp, values)
        if parts is None or (self.walking and not self.have_pattern):
            return
        position, velocity = parts["joints"][:2]
        quat_xyzw, gyro = parts["imu"]
        tick: tuple[Any, ...] = (stamp, position, velocity, quat_xyzw, gyro,
                                 parts["contacts"][0] > 0.5)  # closed > CONTACT_THRESHOLD_N
        if self.stride is not None:
            tick += (parts["joints"][2], np.stack([parts[f"{f}_ft"][0] for f in FEET]))
        if self._awaiting_decision():
            self._held_tick = tick  # served when the decision is in (or at the bridge's re-send, timed out)
            return
        self._held_tick = None  # a held tick the bridge sent again is served now, not again later
        self._control(*tick)

    def direct_tick(self, stamp: int, reading: Any) -> NDArray[np.float64] | None:
        """Composed: the command for the bridge's tick ``stamp`` from its SensorReading (the same
        values /joint_states, /imu and /foot_contacts carry); None until the pattern has come."""
        if (self.walking and not self.have_pattern) or self._awaiting_decision():
            return None  # the composed loop spins the executor and asks again
        return self._control(stamp, reading.joint_position_rad, reading.joint_velocity_rad_s,
                             reading.imu_orientation_xyzw, reading.imu_angular_velocity_rad_s,
                             reading.contact_normal_force_n > CONTACT_THRESHOLD_N,
                             reading.joint_effort_nm, reading.ankle_force_n)

    def _control(self, stamp: int, position: Any, velocity: Any, quat_xyzw: Any, gyro: Any,
                 switches: Any, effort: Any = None, ankle_force: Any = None) -> NDArray[np.float64]:
        """One tick: torques, published (pre-serialized) with the reference and any gait event.
        ``effort`` and ``ankle_force`` (the bridge's joint torques, the 2 x 3 ankle sensor forces):
        read with stride sensing only."""
        if self._last_stamp >= 0 and stamp > self._last_stamp:
            self.dt = (stamp - self._last_stamp) / 1e9  # 1e6 / 1e9 is exactly the in-process 1 / 1000
        if self._pending_shift is not None and stamp - self._pending_shift[1] > PENDING_SHIFT_TIMEOUT_NS:
            self._drop_pending_shift("its pattern change did not come within 0.2 s")
        self._last_stamp = stamp
        tau = self.controller.torques(position, velocity, quat_xyzw, gyro, switches, self.dt)
        live = self.listened.live()
        block = self.block if self.block is not None and self.block.tick_open else None
        per_tick = self.recorder is not None and block is None  # else the block takes the arrays
        sent = not self.composed or JOINT_COMMANDS.name in live
        command = self.cmd_cdr.encode(stamp, tau) if sent or per_tick else b""
        if sent:
            self.pub_cmd.publish(command)
        self.ticks += 1
        reference = None
        if self.walking:  # after the command: off the lockstep path
            c = self.controller
            if per_tick or REFERENCE.name in live:
                reference = self.ref_cdr.encode(stamp, c.q_ref, c.qd_ref)
                if REFERENCE.name in live:
                    self.pub_ref.publish(reference)
            if self.stride is not None:
                q, qd = np.asarray(position, dtype=np.float64), np.asarray(velocity, dtype=np.float64)
                closed = np.asarray(switches, dtype=bool)
                loaded = [bool(closed[list(FOOT_SWITCHES[leg])].any()) for leg in range(len(FEET))]
                force = self.stride.update(q, qd, c.pitch_rad, float(gyro[1]), ankle_force, loaded, c.stance,
                                           c.q_ref, float(np.abs(effort).sum()), self.dt)
                if self.stiffness is not None and self.stiffness.update(force, self.dt):
                    c.set_gains(self.stiffness.applied(self.gains))  # from the next tick, as in process
                if self.posture is not None:
                    offsets = self.posture.update(force, stamp * 1e-9)
                    if offsets is not None:
                        c.set_pattern(c.pattern.with_changes(c_h=offsets[0], c_k=offsets[1]))
            event = self.detector.update(stamp * 1e-9, c.stance, np.asarray(position)[:6], c.pitch_rad,
                                         c.landing_sole_rad)
            if event is not None:
                decided = event.kind == "touchdown" and (self.robot.is_3d or self.stride is not None)
                if self.robot.is_3d and event.kind == "touchdown":
                    event = self._with_rolling_state(event, position, velocity, quat_xyzw, gyro)
                elif self.stride is not None and event.kind == "touchdown":
                    event = dataclasses.replace(event, stride=self.stride.touchdown(
                        q, qd, c.pitch_rad, float(gyro[1]), c.stance))
                msg = gait_event_msg.to_msg(event, self.robot.is_3d)
                # The stamp the deciders echo (the event's, as its message carries it).
                self.gate.open(stamp_ns(msg.header.stamp), time.monotonic(), learner_decides=decided,
                               supervisor_decides=True)
                self.pub_events.publish(msg)
        if block is not None:
            if self.walking:
                block.capture_command(tau, self.controller.q_ref, self.controller.qd_ref)
            else:
                block.capture_command(tau)
        elif self.recorder is not None:
            self.recorder.write_direct(stamp, ((JOINT_COMMANDS, command),) if reference is None else
                                       ((JOINT_COMMANDS, command), (REFERENCE, reference)))
        return tau

    def attach_recorder(self, recorder: Recorder, block: Any = None) -> None:
        """Composed with a recorder node (made with ``DIRECT_TOPICS``): the command and the
        reference handed to it by call, or captured into ``block`` (the bridge's
        ``BlockRecorder``) on the ticks whose state went there."""
        recorder.require_direct(DIRECT_TOPICS)
        self.recorder = recorder
        self.block = block

    def _with_rolling_state(self, event: GaitEvent, position: Any, velocity: Any, quat_xyzw: Any,
                            gyro: Any) -> GaitEvent:
        """A 3D touch-down with the rolling state the balance agent reads (6.3.1; sensed)."""
        model = self.controller.com_model  # type: ignore[attr-defined]
        x, y, z, w = (float(v) for v in quat_xyzw)
        theta, theta_dot = model.rolling_state([float(v) for v in position], [float(v) for v in velocity],
                                               roll_from_quaternion(x, y, z, w),
                                               (float(gyro[0]), float(gyro[1]), float(gyro[2])), event.stance)
        return dataclasses.replace(event, rolling_theta_rad=theta, rolling_theta_dot_rad_s=theta_dot)

    def _publish_diagnostics(self) -> None:
        c = self.controller
        status = DiagnosticStatus(
            level=DiagnosticStatus.OK, name="tfs_controller: walking", message=c.mode,
            values=[KeyValue(key=k, value=str(v)) for k, v in {
                "mode": c.mode,
                "ticks": self.ticks,
                "pattern_received": self.have_pattern,
                "stance": "right" if c.stance == 1 else "left",
                "gait_phase": f"{c.phase:.4f}",
                "touchdowns": c.support.touchdowns,
                "stale_sensor_messages": self.sync.dropped_stale,
                "future_sensor_messages": self.sync.dropped_future,
                "incomplete_ticks": self.sync.dropped_incomplete,
                "rejected_sensor_messages": self.sensors.rejected_total,
                **{f"rejected_{k}": v for k, v in sorted(self.sensors.rejected.items())},
                "rejected_patterns": self.rejected_patterns,
                "phase_shifts": self.phase_shifts,
                "dropped_phase_shifts": self.dropped_phase_shifts,
                "superseded_phase_shifts": self.superseded_phase_shifts,
                "decisions_awaited": self.gate.counts.awaited,
                "decision_timeouts": self.gate.counts.learner_timeouts,
                "supervisor_timeouts": self.gate.counts.supervisor_timeouts,
                "longest_decision_hold_ms": f"{self.gate.counts.longest_hold_s * 1e3:.1f}",
                **({} if self.stiffness is None else {"push_stiffness_activations": self.stiffness.activations}),
                **({} if self.posture is None else {"push_posture_activations": self.posture.activations}),
            }.items()],
        )
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)


def main(argv: list[str] | None = None) -> int:
    return run_node("tfs_controller", ControllerNode, lambda n: n.hot_subscriptions, argv=argv, trigger_last=True,
                    awaited=lambda n: n.decision_subscriptions if n.holding_tick else ())


if __name__ == "__main__":
    sys.exit(main())

"""/mujoco_bridge: MuJoCo stepped by ROS 2 effort commands (message plumbing only).

Lockstep (default): the state of tick k is published stamped with sim time
t_k; the bridge steps only when the command stamped t_k arrives. A command
that has not come within ``lockstep_deadline_s`` of wall time is counted late,
reported on /diagnostics and the state re-sent (it may have been lost); the
tick is never skipped. Realtime mode steps on a wall timer with the newest
valid command instead.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from mujoco_bridge.bridge_params import BRIDGE_PARAMS
from mujoco_bridge.cdr_reader import LearnedLayout
from mujoco_bridge.core.commands import CommandValidator
from mujoco_bridge.core.episode_end import FALL_CHECK_TICKS, SimulationDivergedError, fall_reason
from mujoco_bridge.core.mjcf import standing_hip_height
from mujoco_bridge.core.pushes import Push, PushSchedule, parse_push
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.sim import BipedSim, SimConfig
from mujoco_bridge.core.terrain import parse_terrain
from mujoco_bridge.hot_path import take_one
from mujoco_bridge.listened import Listened
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.ros_params import declare_params
from mujoco_bridge.state_cdr import StateCdr
from mujoco_bridge.state_msgs import (
    FOOT_CONTACTS,
    GROUND_TRUTH_TOPICS,
    IMU,
    JOINT_COMMANDS,
    JOINT_STATES,
    RELIABLE_QOS,
    STATE_TOPICS,
    StateMessages,
    Topic,
    stamp_ns,
    to_time,
)

if TYPE_CHECKING:
    from mujoco_bridge.recorder_node import Recorder

START_SETTLE_S = 1.0
CONTROLLER_INPUTS = (JOINT_STATES, IMU, FOOT_CONTACTS)  # what a separate controller must subscribe to


class BridgeNode(Node):
    def __init__(self, composed: bool = False, **node_kwargs: Any) -> None:
        """``composed``: the controller runs in this process and hands each command over by a
        function call (``direct_command``; tfs_controller.composed_node), not on /joint_commands.
        ``node_kwargs`` go to rclpy's Node (a composed process gives each node its own cli_args)."""
        super().__init__("mujoco_bridge", **node_kwargs)
        self.composed = composed
        p = declare_params(self, BRIDGE_PARAMS, self._on_params)
        self.duration_s: float = p["duration_s"]
        self.deadline_s: float = p["lockstep_deadline_s"]
        self.gt_decimation: int = p["ground_truth_decimation"]
        self.mode: str = p["mode"]
        self.stop_on_fall: bool = p["stop_on_fall"]
        pushes = [parse_push(t.strip(), "pushes") for t in p["pushes"].split(",") if t.strip()]
        self.sim = BipedSim(
            load_robot(p["robot"]),
            parse_terrain(p["terrain"]),
            SimConfig(p["control_rate_hz"], p["physics_timestep_s"]),
            PushSchedule(pushes),
        )
        self.start_state = self._declare_start_state()
        self.sim.reset(*self.start_state)
        self.validator = CommandValidator(self.sim.joint_names)
        self.efforts = np.zeros(len(self.sim.joint_names))
        self.paused = False
        self.finished = False
        self.late_commands = 0
        self.slowest_round_trip_s = 0.0  # wall time from a state's publication to its command's step
        self.stale_commands = 0
        self.rejected_pushes = 0
        self.end_reason = ""  # why the run ended before its duration: a fall, or a diverged simulation
        self.exit_status = 0  # 3: the simulation diverged (the launcher names the node and fails the run)
        self._stand_z = standing_hip_height(self.sim.robot)
        self._late_reported_tick = -1
        self._published_at = time.monotonic()
        self._started = False
        self._ever_commanded = False
        self._wall_start = 0.0
        self._clock_start_ns = 0

        self.recorder: Recorder | None = None  # attach_recorder
        self.block: Any = None  # the recorder's BlockRecorder (attach_recorder by_blocks)
        self.messages = StateMessages(self.sim)
        self.cdr = StateCdr(self.sim)
        self.pub = {
            t.name: self.create_publisher(t.msg_type, t.name, t.qos)
            for t in (*STATE_TOPICS, *GROUND_TRUTH_TOPICS)
        }
        self.listened = Listened(self.pub)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", RELIABLE_QOS)
        # Composed: the commands come by function call; /joint_commands is then only recorded.
        self.command_layout = LearnedLayout(JOINT_COMMANDS.type_name, ("effort",))
        self.sub_commands = None if composed else self.create_subscription(
            JointState, JOINT_COMMANDS.name, self._on_command, JOINT_COMMANDS.qos, raw=True
        )
        self.create_subscription(Float64MultiArray, "/push", self._on_push, RELIABLE_QOS)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self.create_service(Trigger, "~/pause", self._on_pause)
        self.create_service(Trigger, "~/resume", self._on_resume)

        self._start_deadline = time.monotonic() + p["start_wait_s"]
        self.recorder_node: str = p["wait_for_node"]
        self.wait_for_topics = [t.strip() for t in str(p["wait_for_topics"]).split(",") if t.strip()]
        self._ready_since: float | None = None
        self.create_timer(0.01 if self.mode == "lockstep" else 1.0 / p["control_rate_hz"], self._on_timer)
        self.create_timer(1.0, self._publish_diagnostics)
        self.get_logger().info(
            f"{self.mode} at {p['control_rate_hz']:.0f} Hz, physics {p['physics_timestep_s']} s "
            f"({self.sim.config.substeps} substeps), robot {self.sim.robot.name}, terrain {p['terrain']}"
        )

    # --- parameters -----------------------------------------------------------

    def _declare_start_state(self) -> tuple[np.ndarray | None, np.ndarray | None]:
        """``initial_qpos`` / ``initial_qvel``: the run's start (and reset) state; unset: standing."""
        sizes = {"initial_qpos": self.sim.model.nq, "initial_qvel": self.sim.model.nv}
        out: list[np.ndarray | None] = []
        for name, what in (("initial_qpos", "positions"), ("initial_qvel", "velocities")):
            n = sizes[name]
            desc = ParameterDescriptor(
                description=f"start state {what}, MuJoCo qpos / qvel order (planar: root_x, root_z, root_pitch, "
                            "then the joints; 3D: the free joint, then the joints in body-tree order, "
                            "mujoco_bridge.core.mjcf) (m, rad, m/s, rad/s); unset: the standing posture at rest",
                read_only=True,
            )
            self.declare_parameter(name, Parameter.Type.DOUBLE_ARRAY, desc)
            value = self.get_parameter_or(name, None).value
            if value is None or len(value) == 0:
                out.append(None)
                continue
            arr = np.asarray(value, dtype=np.float64)
            if arr.shape != (n,) or not np.all(np.isfinite(arr)):
                raise ValueError(f"parameter {name} needs {n} finite numbers, got {list(value)}")
            out.append(arr)
        return out[0], out[1]

    def _on_params(self, changes: dict[str, Any]) -> None:
        self.duration_s = changes.get("duration_s", self.duration_s)
        self.stop_on_fall = changes.get("stop_on_fall", self.stop_on_fall)
        self.deadline_s = changes.get("lockstep_deadline_s", self.deadline_s)
        self.gt_decimation = changes.get("ground_truth_decimation", self.gt_decimation)

    # --- the tick -------------------------------------------------------------

    def _on_timer(self) -> None:
        now = time.monotonic()
        if not self._started:
            if now < self._start_deadline:
                if not self._graph_ready():
                    return
                if self._ready_since is None:
                    self._ready_since = now
                # A recorder subscribes to the other nodes' topics too, after ours; creating
                # those subscriptions stalls it, and a stall while we stream loses messages.
                if now - self._ready_since < START_SETTLE_S:
                    return
            self._started = True
            self.get_logger().info("tick 0: the graph is ready; stepping")
            self._wall_start = now
            self._clock_start_ns = self.sim.clock_ns
            self.publish_state()
            return
        if self.mode == "realtime":
            if not self.paused and not self.finished:
                self._advance(self.efforts)
            return
        if self.finished or self.paused or now - self._published_at < self.deadline_s:
            return
        # This timer and the command can become ready together (this process was kept off the
        # CPU, not the controller late): a command already waiting is not late.
        if self._take_waiting_command():
            return
        # Before the first command the controller is still starting: waiting, not late.
        if self._ever_commanded and self._late_reported_tick != self.sim.tick:
            self.late_commands += 1
            self._late_reported_tick = self.sim.tick
            self.get_logger().warning(
                f"command for tick {self.sim.tick} late by over {self.deadline_s} s; re-sending state"
            )
            self._publish_diagnostics()
        self.publish_state()  # the state or the command may have been lost

    def _take_waiting_command(self) -> bool:
        """Serve commands already in the queue; whether one of them stepped the simulation."""
        tick = self.sim.tick
        while self.sim.tick == tick and not self.finished:
            if self.sub_commands is None or not take_one(self.sub_commands):
                return False
        return self.sim.tick != tick

    def _graph_ready(self) -> bool:
        """Before tick 0 (within ``start_wait_s``): every state topic has a subscriber, in lockstep a
        controller publishes commands, and the ``wait_for_node`` recorder subscribes to every topic
        that has a publisher, so nothing of the run goes unrecorded."""
        # (composed: the controller reads the state by function call, only a recorder subscribes)
        # (a recorder in this process takes every topic by call: then only the controller's inputs)
        sensed = self.pub.values() if self.recorder is None else [self.pub[t.name] for t in CONTROLLER_INPUTS]
        if not self.composed and not all(pub.get_subscription_count() > 0 for pub in sensed):
            return False
        if self.mode == "lockstep" and self.count_publishers(JOINT_COMMANDS.name) == 0:
            return False
        if any(self.count_publishers(t) == 0 for t in self.wait_for_topics):
            return False
        if not self.recorder_node:
            return True
        direct = set() if self.recorder is None else self.recorder.direct_topics
        for topic, _types in self.get_topic_names_and_types():
            if topic in direct or not self.get_publishers_info_by_topic(topic):
                continue
            if not any(s.node_name == self.recorder_node for s in self.get_subscriptions_info_by_topic(topic)):
                return False
        return True

    def _on_command(self, raw: bytes) -> None:
        """A command payload: read in place if shaped like the last accepted one (cdr_reader)."""
        if self.recorder is not None:  # every command taken, as a subscribed recorder would log it
            self.recorder.write_direct(self.sim.clock_ns, ((JOINT_COMMANDS, raw),))
        fast = self.command_layout.read(raw)
        if fast is not None:
            stamp, (effort,) = fast
            efforts = self.validator.validate_ordered(effort)
        else:
            msg = deserialize_message(raw, JointState)
            stamp = stamp_ns(msg.header.stamp)
            efforts = self.validator.validate(msg.name, msg.effort)
            if efforts is not None and tuple(msg.name) == self.validator.joint_names:
                self.command_layout.learn(raw)
        if self.mode == "realtime":
            if efforts is not None:
                self.efforts = efforts
            return
        if not self._started or self.finished:
            return
        if stamp != self.sim.clock_ns:
            if efforts is not None:
                self.stale_commands += 1
            return
        if self._ever_commanded:  # the first waits for the controller's start-up
            self.slowest_round_trip_s = max(self.slowest_round_trip_s, time.monotonic() - self._published_at)
        self._ever_commanded = True
        if efforts is not None:
            self.efforts = efforts  # a malformed command is dropped: the last valid one holds
        if self.paused:
            return
        self._advance(self.efforts)

    def awaiting_command(self) -> bool:
        """Composed lockstep: the state of this tick is out and no command has stepped it yet."""
        return self._started and not self.finished and not self.paused and self.mode == "lockstep"

    def direct_command(self, efforts: np.ndarray) -> None:
        """A composed controller's command for the current tick: step it (as ``_on_command``)."""
        if self._ever_commanded:
            self.slowest_round_trip_s = max(self.slowest_round_trip_s, time.monotonic() - self._published_at)
        self._ever_commanded = True
        self.efforts = efforts
        self._advance(efforts)

    def _advance(self, efforts: np.ndarray) -> None:
        try:
            self.sim.step(efforts)
        except SimulationDivergedError as err:
            # MuJoCo has reset the state: nothing after this tick is the run's.
            self._end(str(err), exit_status=3, publish=False)
            self.get_logger().error(f"{err}; stopping")
            return
        if self.duration_s > 0.0 and self.sim.clock_ns - self._clock_start_ns >= round(self.duration_s * 1e9):
            self._end("")
            return
        if self.stop_on_fall and self.sim.tick % FALL_CHECK_TICKS == 0:
            reason = fall_reason(self.sim, self._stand_z)
            if reason is not None:
                self._end(f"fell at {self.sim.episode_time_s:.3f} s: {reason}")
                self.get_logger().info(f"{self.end_reason}; the run ends, as an in-process episode does")
                return
        self.publish_state()

    def _end(self, reason: str, exit_status: int = 0, publish: bool = True) -> None:
        if publish:
            self.publish_state()
        self.finished, self.end_reason, self.exit_status = True, reason, exit_status
        self._publish_diagnostics()

    # --- messages -------------------------------------------------------------

    def publish_state(self) -> None:
        """The tick's state, /joint_states last (the controller's trigger), then ground truth:
        pre-serialized from the simulation's arrays (state_cdr), no message objects."""
        self._published_at = time.monotonic()
        sim, live = self.sim, self.listened.live()  # only topics somebody subscribes to (listened.py)
        stamp = sim.clock_ns
        reading = sim.sense()
        block, recorder = self.block, self.recorder
        if block is not None and self.gt_decimation == 1:
            # Recorded by blocks from the arrays: payloads only for the topics with a subscriber.
            recorder.set_time(stamp)  # type: ignore[union-attr]
            block.capture_state(stamp)
            if live:
                cdr = self.cdr
                _send(live, [(t, p.encode(stamp, reading)) for t, p in cdr.state_templates if t.name in live])
                heard = [(t, p) for t, p in cdr.truth_templates if t.name in live]
                if heard:
                    now_truth = sim.ground_truth()
                    _send(live, [(t, p.encode(stamp, now_truth)) for t, p in heard])
            return
        if block is not None:
            block.finish()  # ground truth decimated: per tick from here on (a block holds it every tick)
        payloads = self.cdr.state(stamp, reading)
        _send(live, payloads)
        if sim.tick % self.gt_decimation == 0:
            truth = self.cdr.ground_truth(stamp, sim.ground_truth())
            _send(live, truth)
            payloads = payloads + truth
        if recorder is not None:
            recorder.write_direct(stamp, payloads)

    @staticmethod
    def direct_topics(composed: bool) -> tuple[Topic, ...]:
        """What a recorder in this process records from this node's calls: the per-tick topics and,
        unless the controller is composed too, the commands taken."""
        return (*STATE_TOPICS, *GROUND_TRUTH_TOPICS, *(() if composed else (JOINT_COMMANDS,)))

    def attach_recorder(self, recorder: Recorder, by_blocks: bool = False) -> None:
        """Hand ``recorder`` (made with ``direct_topics``) every tick's payloads (tfs_composed), or,
        ``by_blocks`` (the controller composed too), its arrays: ``self.block``, a BlockRecorder
        the controller captures its command into."""
        recorder.require_direct(self.direct_topics(self.composed))
        self.recorder = recorder
        if by_blocks:
            if not self.composed:
                raise ValueError("recording by blocks needs the controller composed (its command by call)")
            self.block = recorder.record_by_blocks(self.sim)

    # --- pushes, services, diagnostics ----------------------------------------

    def _on_push(self, msg: Float64MultiArray) -> None:
        """data = [start_s, end_s, force_n] in sim time; a start in the past means now."""
        try:
            if len(msg.data) != 3:
                raise ValueError(f"expected [start_s, end_s, force_n], got {len(msg.data)} values")
            start, end, force = (float(v) for v in msg.data)
            if not all(math.isfinite(v) for v in (start, end, force)):  # -inf is no "start in the past"
                raise ValueError(f"values must be finite, got {[start, end, force]}")
            now = self.sim.clock_ns * 1e-9
            push = Push(max(start, now), end, force)
        except ValueError as err:
            self.rejected_pushes += 1
            self.get_logger().warning(f"push dropped: {err}")
            return
        self.sim.pushes.add(push)
        self.get_logger().info(f"push {push.force_n} N from {push.start_s:.3f} s to {push.end_s:.3f} s")

    def _on_reset(self, _req: Trigger.Request, res: Trigger.Response) -> Trigger.Response:
        self.sim.reset(*self.start_state)
        self.efforts[:] = 0.0
        res.success, res.message = True, f"reset to the start state at sim time {self.sim.clock_ns * 1e-9:.3f} s"
        if self._started and not self.finished:
            self.publish_state()
        return res

    def _on_pause(self, _req: Trigger.Request, res: Trigger.Response) -> Trigger.Response:
        self.paused = True
        res.success, res.message = True, f"paused at sim time {self.sim.clock_ns * 1e-9:.3f} s"
        return res

    def _on_resume(self, _req: Trigger.Request, res: Trigger.Response) -> Trigger.Response:
        was_paused, self.paused = self.paused, False
        res.success, res.message = True, "resumed" if was_paused else "was not paused"
        if was_paused and self._started and not self.finished and self.mode == "lockstep":
            self.publish_state()  # the controller answers again; stepping goes on
        return res

    def real_time_factor(self) -> float:
        wall = time.monotonic() - self._wall_start
        sim = (self.sim.clock_ns - self._clock_start_ns) * 1e-9
        return sim / wall if self._started and wall > 0 else 0.0

    def _publish_diagnostics(self) -> None:
        warnings = self.sim.warnings()
        rejected = self.validator.rejected
        level = DiagnosticStatus.OK
        message = "finished" if self.finished else ("paused" if self.paused else "running")
        if self.exit_status:
            level, message = DiagnosticStatus.ERROR, self.end_reason
        elif self.late_commands or self.validator.rejected_total or warnings:
            level = DiagnosticStatus.WARN
            message += "; late or rejected commands or simulation warnings"
        values = {
            "mode": self.mode,
            "tick": self.sim.tick,
            "sim_time_s": f"{self.sim.clock_ns * 1e-9:.3f}",
            "real_time_factor": f"{self.real_time_factor():.3f}",
            "control_rate_hz": f"{1e9 / self.sim.config.control_period_ns:.1f}",
            "late_commands": self.late_commands,
            "slowest_round_trip_ms": f"{self.slowest_round_trip_s * 1e3:.1f}",
            "stale_commands": self.stale_commands,
            "rejected_commands": self.validator.rejected_total,
            **{f"rejected_{k}": v for k, v in sorted(rejected.items())},
            "rejected_pushes": self.rejected_pushes,
            "mujoco_warnings": sum(warnings.values()),
            "finished": self.finished,
            "end_reason": self.end_reason,
        }
        status = DiagnosticStatus(
            level=level, name="mujoco_bridge: simulation", message=message, hardware_id="mujoco",
            values=[KeyValue(key=k, value=str(v)) for k, v in values.items()],
        )
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = to_time(self.sim.clock_ns)
        self.pub_diag.publish(msg)


def _send(live: dict[str, Any], payloads: list[tuple[Topic, bytes]]) -> None:
    """Publish each payload whose topic has a live (subscribed) publisher."""
    for topic, data in payloads:
        pub = live.get(topic.name)
        if pub is not None:
            pub.publish(data)


def report_and_drain(node: BridgeNode, spin: Callable[[float], None]) -> None:
    node.get_logger().info(
        f"done: {node.sim.clock_ns * 1e-9:.3f} s simulated, real-time factor "
        f"{node.real_time_factor():.3f}, late commands {node.late_commands} "
        f"(slowest round trip {node.slowest_round_trip_s * 1e3:.1f} ms), "
        f"rejected commands {node.validator.rejected_total}"
    )
    spin(0.5)  # let subscribers (the recorder) take the last messages


def main(argv: list[str] | None = None) -> int:
    return run_node(
        "mujoco_bridge", BridgeNode, lambda n: [s for s in (n.sub_commands,) if s is not None], lambda n: n.finished,
        report_and_drain, argv,
        exit_status=lambda n: n.exit_status,
    )


if __name__ == "__main__":
    sys.exit(main())

"""/tfs_pattern_gen: owns the gait pattern and its online parameters (message plumbing only).

Publishes, latched, on start and after every accepted parameter change:
- ``/tfs_pattern`` (std_msgs/Float64MultiArray, layout ``tfs_pattern_v1``):
  the pattern's parameters, which the controller plays phase-continuously;
- ``/tfs_pattern/cycle`` (trajectory_msgs/JointTrajectory): the reference of one
  gait cycle (joint targets, rates, accelerations every 10 ms), for users and tools.

Besides the pattern's online parameters it holds ``slope_rad``, the terrain slope
the swing sole follows (/tfs_supervisor's slope adaptation sets it, 5.3); it is
no pattern parameter, /tfs_pattern carries it next to them.
"""

from __future__ import annotations

import dataclasses
import sys
from typing import Any

import numpy as np
from builtin_interfaces.msg import Duration
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.timer import Timer
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.node_runner import run_node
from mujoco_bridge.ros_params import declare_params
from tfs_pattern_gen.core.frontal import FrontalPattern
from tfs_pattern_gen.core.pattern_file import load_pattern, online_values, sagittal_values
from tfs_pattern_gen.core.pattern_msg import FIELDS, FIELDS_3D, LAYOUT_LABEL, LAYOUT_LABEL_3D, pattern_to_array
from tfs_pattern_gen.core.tfs import JOINT_NAMES, TfsPattern
from tfs_pattern_gen.pattern_gen_params import (
    BALANCE_PARAMS,
    BASIC_PATTERN_PARAM,
    ONLINE_PARAMS,
    PATTERN_FILE_PARAMS,
    SLOPE_PARAM,
)

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
CYCLE_SAMPLE_S = 0.01
CYCLE_EXTRA_NAMES = ("gait_phase", "support_leg")
FRONTAL_PARAM_NAMES = ("frontal_r", "frontal_c_rad", "frontal_c1_rad", "frontal_phi_m_s")


class PatternGenNode(Node):
    def __init__(self) -> None:
        super().__init__("tfs_pattern_gen")
        files = declare_params(self, PATTERN_FILE_PARAMS)
        loaded = load_pattern(files["pattern"])
        base = loaded.pattern
        # The posture the file walks: its c_h / c_k overrides where it has them (a posture chosen
        # by walking, tfs posture), else the chromosome's planned genes, as in-process runs.
        from_file = online_values(loaded)
        specs = tuple(dataclasses.replace(s, default=from_file.get(s.name, s.default))
                      for s in (*ONLINE_PARAMS, *BALANCE_PARAMS))
        # Start: the slope the pattern was made for, as in-process runs.
        slope = dataclasses.replace(SLOPE_PARAM, default=float(loaded.slope_rad))
        basic = dataclasses.replace(BASIC_PATTERN_PARAM, default=str(files["pattern"]))
        self.frontal_file = loaded.frontal  # None: a planar pattern (the frontal parameters do not apply)
        self.pattern_name = loaded.name
        p = declare_params(self, (*specs, slope, basic), self._on_change)
        self.slope_rad: float = p["slope_rad"]
        self.pattern = self._apply(base, p)
        self.frontal = {k: p[k] for k in FRONTAL_PARAM_NAMES}
        self.pub_pattern = self.create_publisher(Float64MultiArray, "/tfs_pattern", LATCHED)
        self.pub_cycle = self.create_publisher(JointTrajectory, "/tfs_pattern/cycle", LATCHED)
        self.changes = 0
        # The sampled cycle (~10 ms to build) goes out after the parameter service has answered:
        # a supervisor's acknowledgement, and so the controller's held tick, waits for that answer.
        self._cycle_timer: Timer | None = None
        self.publish()
        self.get_logger().info(f"pattern {loaded.name}: omega_h {self.pattern.omega_h_rad_s} rad/s")

    @staticmethod
    def _apply(pattern: TfsPattern, values: dict[str, Any]) -> TfsPattern:
        keys = {"omega_h_rad_s": "omega_h_rad_s", "R_I": "R_I", "R_II": "R_II", "c_h_rad": "c_h", "c_k_rad": "c_k"}
        return pattern.with_changes(**{keys[k]: float(v) for k, v in values.items() if k in keys})

    def _on_change(self, changes: dict[str, Any]) -> None:
        """Accepted by the ParamSpec ranges; the pattern itself may still refuse (ValueError)."""
        if not hasattr(self, "pub_pattern"):
            return  # start-up values, applied in __init__
        pattern, frontal_file, name = self.pattern, self.frontal_file, self.pattern_name
        if "basic_pattern" in changes:
            pattern, frontal_file, name = self._basic_pattern(str(changes["basic_pattern"]))  # ValueError: refused
        frontal = {**self.frontal, **{k: v for k, v in changes.items() if k in FRONTAL_PARAM_NAMES}}
        if any(k in FRONTAL_PARAM_NAMES for k in changes) or "basic_pattern" in changes:
            self._frontal_for(frontal, changes, frontal_file, name)  # ValueError: refused, nothing changed
        self.pattern = self._apply(pattern, changes)
        self.frontal_file, self.pattern_name = frontal_file, name
        self.slope_rad = float(changes.get("slope_rad", self.slope_rad))
        self.frontal = frontal
        self.changes += 1
        self.publish()
        self.get_logger().info(f"pattern changed: {changes}")

    def _basic_pattern(self, name_or_path: str) -> tuple[TfsPattern, FrontalPattern | None, str]:
        """Another basic pattern (variable-speed walking, thesis 6.4, 7.3): its chromosome and frontal
        reference, with this node's online values, which the same call may set (phase kept: the
        controller plays the new pattern from its current phase). ValueError: refused, with why."""
        try:
            loaded = load_pattern(name_or_path)
        except ConfigError as err:
            raise ValueError(f"basic_pattern: {err}") from None
        if (loaded.frontal is None) != (self.frontal_file is None):
            kind = "3D" if self.frontal_file is not None else "planar"
            raise ValueError(f"basic_pattern: {loaded.name} is not {kind}, as the walk's pattern is")
        return self._apply(loaded.pattern, sagittal_values(self.pattern)), loaded.frontal, loaded.name

    def frontal_pattern(self) -> FrontalPattern | None:
        """The file's frontal reference with this node's frontal parameters (eqs 6.8, 6.11, 7.1)."""
        return self._frontal_for(self.frontal, {}, self.frontal_file, self.pattern_name)

    def _frontal_for(self, values: dict[str, Any], changes: dict[str, Any], f: FrontalPattern | None,
                     pattern_name: str) -> FrontalPattern | None:
        """``values`` applied to frontal reference ``f`` (the basic pattern's); ValueError naming a
        changed parameter the pattern has no place for (c1 without eq 6.11's halves, phi without damping)."""
        if f is None:
            if any(k in FRONTAL_PARAM_NAMES for k in changes):
                raise ValueError(f"pattern {pattern_name} is planar: it has no frontal reference")
            return None
        out = FrontalPattern(f.d, float(values["frontal_r"]), float(values["frontal_c_rad"]), f.halves, f.damping)
        c1, phi = float(values["frontal_c1_rad"]), float(values["frontal_phi_m_s"])
        if f.halves is None:
            if "frontal_c1_rad" in changes:
                raise ValueError(f"frontal_c1_rad: pattern {pattern_name} has no eq 6.11 two-half frontal "
                                 "reference (c1, R1, c2)")
        else:
            out = out.with_c1(c1)
        if f.damping is None:
            if "frontal_phi_m_s" in changes:
                raise ValueError(f"frontal_phi_m_s: pattern {pattern_name} has no damping reference "
                                 "(frontal: damping:, strategy 2)")
        else:
            out = out.with_damping(f.damping.with_phi(phi))
        return out

    def publish(self) -> None:
        msg = Float64MultiArray()
        frontal = self.frontal_pattern()
        label, fields = (LAYOUT_LABEL, FIELDS) if frontal is None else (LAYOUT_LABEL_3D, FIELDS_3D)
        msg.layout.dim = [MultiArrayDimension(label=label, size=len(fields), stride=len(fields))]
        msg.data = pattern_to_array(self.pattern, self.slope_rad, frontal)
        self.pub_pattern.publish(msg)
        if self._cycle_timer is None:
            self._cycle_timer = self.create_timer(0.0, self._publish_cycle,
                                                  clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _publish_cycle(self) -> None:
        if self._cycle_timer is not None:
            self.destroy_timer(self._cycle_timer)  # one shot: the next change makes another
            self._cycle_timer = None
        self.pub_cycle.publish(self._cycle())

    def _cycle(self) -> JointTrajectory:
        period = self.pattern.cycle_period_s
        t = np.arange(0.0, period, CYCLE_SAMPLE_S)
        ref = self.pattern.at_time(t, self.slope_rad)
        # Two named entries after the joints carry the timeline: the gait phase (0-1) and the
        # planned support leg (0 left, 1 right), as JointTrajectory has no other place for them.
        traj = JointTrajectory(joint_names=[*JOINT_NAMES, *CYCLE_EXTRA_NAMES])
        traj.header.stamp = self.get_clock().now().to_msg()
        for i, ti in enumerate(t):
            sec = int(ti)
            traj.points.append(JointTrajectoryPoint(
                positions=[*ref.q[:, i].tolist(), float(ref.phase[i]), float(ref.support[i])],
                velocities=[*ref.qd[:, i].tolist(), 1.0 / period, 0.0],
                accelerations=[*ref.qdd[:, i].tolist(), 0.0, 0.0],
                time_from_start=Duration(sec=sec, nanosec=round((ti - sec) * 1e9)),
            ))
        return traj


def main(argv: list[str] | None = None) -> int:
    return run_node("tfs_pattern_gen", PatternGenNode, lambda n: [], argv=argv)


if __name__ == "__main__":
    sys.exit(main())

"""The bridge and the walking controller as two nodes in one process (``tfs walk --mode graph
--compose``, ``tfs launch --compose``), the tick handed over by a function call, as
gz_ros2_control runs its controllers inside the simulator's step.

Each node keeps its name, parameters, services and topics: the state is still published (the
recorder and any other subscriber get every tick), the controller still publishes
/joint_commands and its reference, and the supervisor and pattern generator still talk to it
over DDS. Only the two hops of a lockstep tick (state to the controller, command back) become
a call: ``BridgeNode.direct_command(ControllerNode.direct_tick(stamp, sim.sense()))``.

Command line: ``tfs_composed --node mujoco_bridge ROS_ARGS... --node tfs_controller ROS_ARGS...``;
each group is that node's ``--ros-args`` (name, parameter files, ``-p``), as the launcher
builds them for separate processes.
"""

from __future__ import annotations

import sys
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor

from mujoco_bridge.bridge_node import BridgeNode, report_and_drain
from mujoco_bridge.node_runner import init_with_stop_flag, leave
from mujoco_bridge.ros_params import guard_parameter_services, guard_sim_clock
from tfs_controller.controller_node import ControllerNode

NODES = ("mujoco_bridge", "tfs_controller")
HOUSEKEEPING_PERIOD_S = 0.01  # wall time between executor spins (services, parameters, patterns)


def split_node_args(argv: list[str]) -> dict[str, list[str]]:
    """``--node NAME args... --node NAME args...`` -> {NAME: args}; ValueError when malformed."""
    groups: dict[str, list[str]] = {}
    current: list[str] | None = None
    it = iter(argv)
    for arg in it:
        if arg == "--node":
            name = next(it, None)
            if name not in NODES:
                raise ValueError(f"--node takes one of {', '.join(NODES)}, got {name!r}")
            current = groups.setdefault(name, [])
        elif current is None:
            raise ValueError(f"argument {arg!r} before any --node NAME")
        else:
            current.append(arg)
    missing = [n for n in NODES if n not in groups]
    if missing:
        raise ValueError(f"missing --node {' and --node '.join(missing)}")
    return groups


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    try:
        groups = split_node_args(argv)
    except ValueError as err:
        print(f"tfs_composed: error: {err}", file=sys.stderr)
        return 2
    stopping = init_with_stop_flag([sys.argv[0]])
    try:
        bridge = BridgeNode(composed=True, cli_args=groups["mujoco_bridge"], use_global_arguments=False)
        controller = ControllerNode(composed=True, cli_args=groups["tfs_controller"], use_global_arguments=False)
    except ValueError as err:  # ConfigError included: names the file and field
        print(f"tfs_composed: error: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    executor = SingleThreadedExecutor()
    for node in (bridge, controller):
        guard_parameter_services(node)
        guard_sim_clock(node)
        executor.add_node(node)
    last_housekeeping = 0.0
    try:
        while not stopping.is_set() and not bridge.finished:
            now = time.monotonic()
            if now - last_housekeeping >= HOUSEKEEPING_PERIOD_S:
                last_housekeeping = now
                executor.spin_once(timeout_sec=0.0)
            if bridge.awaiting_command():
                tau = controller.direct_tick(bridge.sim.clock_ns, bridge.sim.sense())
                if tau is not None:
                    bridge.direct_command(tau)
                    continue
            executor.spin_once(timeout_sec=0.001)  # waiting: the start, a pattern, a pause
        if not stopping.is_set():
            report_and_drain(bridge, lambda seconds: _spin_for(executor, seconds))
    finally:
        status = bridge.exit_status
    leave(status)  # no DDS teardown: see node_runner.leave


def _spin_for(executor: SingleThreadedExecutor, seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.02)


if __name__ == "__main__":
    sys.exit(main())

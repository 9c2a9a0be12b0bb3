"""Nodes of the walking graph in one process, the tick handed over by function calls, as
gz_ros2_control runs its controllers inside the simulator's step.

- ``mujoco_bridge`` + ``tfs_controller`` (``tfs walk --mode graph --compose``, ``tfs launch
  --compose``): only the two hops of a lockstep tick (state to the controller, command back)
  become a call: ``BridgeNode.direct_command(ControllerNode.direct_tick(stamp, sim.sense()))``.
- ``mujoco_bridge`` + ``recorder`` (every recorded graph run; ``--recorder-process`` keeps the
  recorder apart): the bag is written where the bytes are made. The bridge hands the recorder
  its per-tick payloads and the commands it takes (``Recorder.write_direct``) instead of
  sending twelve topics a tick to another process; the recorder still subscribes to every
  other topic of the graph. With the controller composed too, it hands over its command and
  reference the same way.

Each node keeps its name, parameters, services and topics: the state is still published (any
other subscriber gets every tick), and the supervisor and pattern generator still talk to the
controller over DDS.

Command line: ``tfs_composed --node mujoco_bridge ROS_ARGS... [--node tfs_controller
ROS_ARGS...] [--node recorder ROS_ARGS...]``; each group is that node's ``--ros-args`` (name,
parameter files, ``-p``), as the launcher builds them for separate processes.
"""

from __future__ import annotations

import sys
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.subscription import Subscription

from mujoco_bridge.bridge_node import BridgeNode, report_and_drain
from mujoco_bridge.hot_path import HotPathSpinner
from mujoco_bridge.node_runner import init_with_stop_flag, leave
from mujoco_bridge.recorder_node import Recorder
from mujoco_bridge.recorder_node import close as close_recorder
from mujoco_bridge.ros_params import guard_parameter_services, guard_sim_clock
from tfs_controller.controller_node import DIRECT_TOPICS as CONTROLLER_DIRECT_TOPICS
from tfs_controller.controller_node import ControllerNode

NODES = ("mujoco_bridge", "tfs_controller", "recorder")
HOUSEKEEPING_PERIOD_S = 0.01  # wall time between executor spins (services, parameters, patterns)


def split_node_args(argv: list[str]) -> dict[str, list[str]]:
    """``--node NAME args... --node NAME args...`` -> {NAME: args}; ValueError when malformed
    (the bridge and at least one other node are needed)."""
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
    if "mujoco_bridge" not in groups or len(groups) < 2:
        raise ValueError("needs --node mujoco_bridge and --node tfs_controller or --node recorder")
    return groups


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    try:
        groups = split_node_args(argv)
    except ValueError as err:
        print(f"tfs_composed: error: {err}", file=sys.stderr)
        return 2
    stopping = init_with_stop_flag([sys.argv[0]])
    recorder: Recorder | None = None
    controller: ControllerNode | None = None
    try:
        composed = "tfs_controller" in groups
        if "recorder" in groups:  # first: a bag destination that cannot be written stops the start
            direct = BridgeNode.direct_topics(composed) + (CONTROLLER_DIRECT_TOPICS if composed else ())
            recorder = Recorder(direct_topics=direct, cli_args=groups["recorder"], use_global_arguments=False)
        bridge = BridgeNode(composed=composed, cli_args=groups["mujoco_bridge"], use_global_arguments=False)
        if "tfs_controller" in groups:
            controller = ControllerNode(composed=True, cli_args=groups["tfs_controller"], use_global_arguments=False)
    except Exception as err:  # ConfigError included: names the file and field; a bag_dir that exists
        print(f"tfs_composed: error: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    if recorder is not None:
        # Bridge, controller and recorder together: the tick's topics recorded by blocks.
        bridge.attach_recorder(recorder, by_blocks=controller is not None)
        if controller is not None:
            controller.attach_recorder(recorder, bridge.block)
    executor = SingleThreadedExecutor()
    # The recorder's services and timers (discovery, wall-time flush) every 0.1 s, on an executor
    # of their own; its subscriptions are drained every housekeeping period.
    recorder_executor = None if recorder is None else SingleThreadedExecutor()
    for node in (bridge, controller, recorder):
        if node is None:
            continue
        guard_parameter_services(node)
        guard_sim_clock(node)
        (recorder_executor if node is recorder else executor).add_node(node)  # type: ignore[union-attr]
    drained: list[Subscription] = [] if recorder is None else recorder.hot  # grows as it discovers topics
    spinner = HotPathSpinner(bridge, [] if controller is not None or bridge.sub_commands is None
                             else [bridge.sub_commands], executor, HOUSEKEEPING_PERIOD_S, drained=drained,
                             slow_executor=recorder_executor)
    try:
        while not stopping.is_set() and not bridge.finished:
            if controller is None:
                spinner.spin_once(timeout_s=0.1)
                continue
            spinner.housekeeping()
            if bridge.awaiting_command():
                tau = controller.direct_tick(bridge.sim.clock_ns, bridge.sim.sense())
                if tau is not None:
                    bridge.direct_command(tau)
                    continue
            executor.spin_once(timeout_sec=0.001)  # waiting: the start, a pattern, a pause
        if controller is not None and bridge.finished and not bridge.exit_status:
            controller.direct_tick(bridge.sim.clock_ns, bridge.sim.sense())  # the last state answered
            # too, unused, as a controller process answers it
        if not stopping.is_set():
            report_and_drain(bridge, lambda seconds: _spin_for(spinner, seconds))
    finally:
        if recorder is not None:
            close_recorder(recorder)
        status = bridge.exit_status
    leave(status)  # no DDS teardown: see node_runner.leave


def _spin_for(spinner: HotPathSpinner, seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        spinner.spin_once(timeout_s=0.02)


if __name__ == "__main__":
    sys.exit(main())

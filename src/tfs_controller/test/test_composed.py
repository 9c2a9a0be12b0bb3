"""The composed bridge + controller process: its command line and the launch graph it replaces."""

from __future__ import annotations

import pytest

from mujoco_bridge.core.launch_description import ComposedLaunch, NodeLaunch, compose
from tfs_controller.composed_node import split_node_args


def test_each_node_gets_its_own_ros_args() -> None:
    groups = split_node_args(["--node", "mujoco_bridge", "--ros-args", "-p", "a:=1",
                              "--node", "tfs_controller", "--ros-args", "-p", "mode:=walk"])
    assert groups == {"mujoco_bridge": ["--ros-args", "-p", "a:=1"],
                      "tfs_controller": ["--ros-args", "-p", "mode:=walk"]}


@pytest.mark.parametrize("argv", [["-p", "x:=1"], ["--node", "recorder"], ["--node", "mujoco_bridge"]])
def test_a_malformed_command_line_is_refused(argv: list[str]) -> None:
    with pytest.raises(ValueError):
        split_node_args(argv)


def test_compose_puts_bridge_and_controller_in_one_process_where_the_bridge_was() -> None:
    nodes = [NodeLaunch("mujoco_bridge", "recorder", "recorder"),
             NodeLaunch("tfs_controller", "tfs_controller", "tfs_controller", params={"mode": "walk"}),
             NodeLaunch("mujoco_bridge", "mujoco_bridge", "mujoco_bridge", params={"robot": "nusbip"})]
    out = compose(nodes)
    assert [n.name for n in out] == ["recorder", "mujoco_bridge"]
    composed = out[1]
    assert isinstance(composed, ComposedLaunch) and composed.executable == "tfs_composed"
    args = composed.ros_args()
    assert args[:2] == ["--node", "mujoco_bridge"] and "robot:='nusbip'" in args
    assert args[args.index("tfs_controller") - 1] == "--node" and "mode:='walk'" in args
    with pytest.raises(ValueError, match="tfs_controller"):
        compose([nodes[0], nodes[2]])

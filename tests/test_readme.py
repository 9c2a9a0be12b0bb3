"""The README's interface table covers every parameter and topic the nodes declare."""

from __future__ import annotations

from pathlib import Path

from mujoco_bridge.bridge_params import BRIDGE_PARAMS
from mujoco_bridge.robot_tf import ROBOT_DESCRIPTION_TOPIC, TF_TOPIC
from mujoco_bridge.state_msgs import GROUND_TRUTH_TOPICS, JOINT_COMMANDS, REFERENCE, STATE_TOPICS
from tfs_controller.controller_node import PHASE_SHIFT_TOPIC
from tfs_controller.controller_params import CONTROLLER_PARAMS, GAIN_PARAMS
from tfs_controller.supervisor_node import SUPERVISOR_NODE_PARAMS
from tfs_learning.balance_agent_node import ACTION_TOPIC, BALANCE_AGENT_PARAMS
from tfs_pattern_gen.pattern_gen_params import BALANCE_PARAMS, ONLINE_PARAMS, PATTERN_FILE_PARAMS, SLOPE_PARAM

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def test_every_parameter_is_documented() -> None:
    specs = (*BRIDGE_PARAMS, *CONTROLLER_PARAMS, *GAIN_PARAMS, *PATTERN_FILE_PARAMS, *ONLINE_PARAMS,
             SLOPE_PARAM, *SUPERVISOR_NODE_PARAMS, *BALANCE_PARAMS, *BALANCE_AGENT_PARAMS)
    names = [s.name for s in specs]
    names += ["bag_dir", "scenario", "topics", "flush_period_s", "robot", "use_sim_time", "initial_qpos",
              "initial_qvel"]
    missing = [n for n in names if f"`{n}`" not in README]
    assert not missing, f"README lacks parameters {missing}"


def test_every_topic_is_documented() -> None:
    topics = [t.name for t in (*STATE_TOPICS, *GROUND_TRUTH_TOPICS, JOINT_COMMANDS, REFERENCE)]
    topics += ["/push", "/diagnostics", "/tfs_pattern", "/tfs_pattern/cycle", "/gait_events", PHASE_SHIFT_TOPIC,
               ROBOT_DESCRIPTION_TOPIC, TF_TOPIC, ACTION_TOPIC]
    missing = [t for t in topics if f"`{t}`" not in README]
    assert not missing, f"README lacks topics {missing}"


def test_readme_shows_the_two_commands() -> None:
    assert "make run" in README and "make test" in README

"""Launch descriptions, scenarios, parameter specs and command-line values."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from mujoco_bridge.bridge_params import BRIDGE_PARAMS
from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.launch_description import load_launch
from mujoco_bridge.core.param_spec import ParamSpec
from mujoco_bridge.core.param_value import parse_cli_value
from mujoco_bridge.core.scenario import load_scenario


def test_shipped_scenario_resolves_to_its_nodes_with_parameters() -> None:
    sc = load_scenario("stand")
    nodes = load_launch(sc.launch_file, {**sc.launch_args(), "bag_dir": "/tmp/x"})
    names = [n.name for n in nodes]
    assert names == ["recorder", "mujoco_bridge", "tfs_controller"]
    bridge = nodes[1]
    assert bridge.params["duration_s"] == "10.0"
    args = bridge.ros_args()
    assert "__node:=mujoco_bridge" in args
    assert "pushes:=''" in args  # an empty string stays a string for the YAML parser
    assert all(Path(f).is_file() for f in bridge.param_files)


def test_launch_file_errors_name_the_field(tmp_path: Path) -> None:
    f = tmp_path / "x.launch.yaml"
    f.write_text("launch:\n  - node: {pkg: a, exec: b}\n")
    with pytest.raises(ConfigError, match="name: missing"):
        load_launch(f)
    f.write_text("launch:\n  - node: {pkg: a, exec: b, name: c, param: [{name: x, value: $(var nope)}]}\n")
    with pytest.raises(ConfigError, match=r"\$\(var nope\)"):
        load_launch(f)
    f.write_text("launch:\n  - arg: {name: robot, default: nusbip}\n")
    with pytest.raises(ConfigError, match="not a launch argument"):
        load_launch(f, {"robot": "r", "speed": "3"})


def test_scenario_validation(tmp_path: Path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text("name: s\nduration_s: -1\n")
    with pytest.raises(ConfigError, match="duration_s"):
        load_scenario(str(f))
    f.write_text("name: s\nspeed: 3\n")
    with pytest.raises(ConfigError, match="speed: unknown field"):
        load_scenario(str(f))
    f.write_text("name: s\npushes: ['1:2:30', {start_s: 3, end_s: 4, force_n: -20}]\n")
    assert [p.force_n for p in load_scenario(str(f)).pushes] == [30.0, -20.0]
    f.write_text("name: s\nagent: walker\n")
    with pytest.raises(ConfigError, match="agent: must be one of none, balance, stride"):
        load_scenario(str(f))
    f.write_text("name: s\nagent: stride\n")
    assert load_scenario(str(f)).agent == "stride"
    assert load_scenario("walk_hoap1_balance").agent == "balance"
    for bad in ("1.5", "-0.1", ".nan", "yes"):
        f.write_text(f"name: s\nheading_gain: {bad}\n")
        with pytest.raises(ConfigError, match=r"heading_gain: must be a number within 0 \.\. 1"):
            load_scenario(str(f))
    f.write_text("name: s\nheading_gain: 0.5\n")
    assert load_scenario(str(f)).heading_gain == 0.5


def test_param_spec_refuses_with_a_reason() -> None:
    spec = ParamSpec("omega_h_rad_s", 4.36, "stride frequency", "rad/s", 1.0, 10.0)
    assert spec.check(5.0) is None
    assert "finite" in (spec.check(math.nan) or "")
    assert "maximum 10.0" in (spec.check(11.0) or "")
    assert "minimum" in (spec.check(0.5) or "")
    mode = ParamSpec("mode", "lockstep", "", choices=("lockstep", "realtime"))
    assert "one of" in (mode.check("fast") or "")


def test_every_bridge_default_passes_its_own_check() -> None:
    for spec in BRIDGE_PARAMS:
        assert spec.check(spec.default) is None, spec.name


@pytest.mark.parametrize(
    ("text", "current", "expected"),
    [("4.8", 4.36, 4.8), ("5", 4.36, 5.0), ("1e9", 0.1, 1e9), ("true", False, True), ("abc", "x", "abc"),
     ("3", 2, 3)],
)
def test_cli_values_parse_like_ros2_param_set(text: str, current: object, expected: object) -> None:
    value = parse_cli_value(text, current)
    assert value == expected and type(value) is type(expected)


def test_nan_and_inf_are_floats_so_the_node_can_refuse_them() -> None:
    assert math.isnan(parse_cli_value("nan", 1.0))
    assert parse_cli_value("-inf", 1.0) == -math.inf


def test_speed_stages_are_validated_in_order(tmp_path: Path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text("name: s\nspeed_stages: [{at_step: 6, pattern: a}, {at_step: 20, pattern: b}]\n")
    assert [(st.at_step, st.pattern) for st in load_scenario(str(f)).speed_stages] == [(6, "a"), (20, "b")]
    for bad, field in (("[{at_step: 0, pattern: a}]", r"speed_stages\[0\]\.at_step: must be a touch-down count"),
                       ("[{at_step: 2.5, pattern: a}]", r"speed_stages\[0\]\.at_step"),
                       ("[{at_step: 6, pattern: a}, {at_step: 6, pattern: b}]",
                        r"speed_stages\[1\]\.at_step: must come after the stage before"),
                       ("[{at_step: 6}]", r"speed_stages\[0\]: must be a mapping with exactly at_step and pattern"),
                       ("[{at_step: 6, pattern: ''}]", r"speed_stages\[0\]\.pattern"),
                       ("{at_step: 6}", "speed_stages: must be a list")):
        f.write_text(f"name: s\nspeed_stages: {bad}\n")
        with pytest.raises(ConfigError, match=field):
            load_scenario(str(f))

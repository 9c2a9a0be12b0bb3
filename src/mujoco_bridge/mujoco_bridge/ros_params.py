"""rclpy side of ParamSpec: descriptors with ranges, and refusal with a reason."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from mujoco_bridge.core.param_spec import ParamSpec


def declare_params(
    node: Node,
    specs: Sequence[ParamSpec],
    on_change: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Declare ``specs`` on ``node``; return their start values.

    Later sets through the parameter services are checked against each spec
    (range, finiteness, choices) and refused with a reason, keeping the old
    value; accepted changes are handed to ``on_change`` as {name: value}.
    """
    by_name = {s.name: s for s in specs}
    for spec in specs:
        descriptor = ParameterDescriptor(
            description=f"{spec.description} [{spec.unit}]" if spec.unit else spec.description,
            read_only=spec.read_only,
        )
        if spec.low is not None and spec.high is not None:
            if isinstance(spec.default, float):
                descriptor.floating_point_range = [FloatingPointRange(from_value=spec.low, to_value=spec.high)]
            elif isinstance(spec.default, int) and not isinstance(spec.default, bool):
                descriptor.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high))]
        if spec.choices:
            descriptor.additional_constraints = "one of: " + ", ".join(spec.choices)
        node.declare_parameter(spec.name, spec.default, descriptor)

    values: dict[str, Any] = {}
    for spec in specs:
        value = node.get_parameter(spec.name).value
        reason = spec.check(value)
        if reason is not None:
            raise ValueError(f"parameter {reason}")
        values[spec.name] = value

    def validate(params: list[Parameter]) -> SetParametersResult:
        changes: dict[str, Any] = {}
        for p in params:
            spec = by_name.get(p.name)
            if spec is None:
                continue  # e.g. use_sim_time, handled by rclpy itself
            reason = spec.check(p.value)
            if reason is not None:
                return SetParametersResult(successful=False, reason=reason)
            changes[p.name] = p.value
        if changes and on_change is not None:
            try:
                on_change(changes)
            except ValueError as err:
                return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(validate)
    return values

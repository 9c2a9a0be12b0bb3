"""rclpy side of ParamSpec: descriptors with ranges, and refusal with a reason."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rcl_interfaces.srv import SetParameters, SetParametersAtomically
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


_TYPE_CODES = frozenset(t.value for t in Parameter.Type)


def guard_parameter_services(node: Node) -> None:
    """Refuse, with a reason, set requests that carry an unknown ParameterValue type code.

    rclpy's parameter service (7.1.6) turns such a request (type 10 or 255, say: any
    client can send one) into a ValueError raised in the executor, and the node dies
    of one bad ``set_parameters`` call; found by fuzzing the service. Each unknown-typed
    parameter is refused here; the others of the request go on as before.
    """
    for srv in node.services:
        if srv.srv_type is SetParameters:
            srv.callback = _guard_set(srv.callback)
        elif srv.srv_type is SetParametersAtomically:
            srv.callback = _guard_set_atomically(srv.callback)


def _unknown_type(p: Any) -> str | None:
    code = p.value.type
    return None if code in _TYPE_CODES else f"parameter {p.name!r:.80}: unknown parameter type code {code}"


def _guard_set(callback: Callable[[Any, Any], Any]) -> Callable[[Any, Any], Any]:
    def guarded(request: Any, response: Any) -> Any:
        reasons = [_unknown_type(p) for p in request.parameters]
        if not any(reasons):
            return callback(request, response)
        known = [p for p, r in zip(request.parameters, reasons, strict=True) if r is None]
        done = iter(callback(SetParameters.Request(parameters=known), SetParameters.Response()).results)
        response.results = [next(done) if r is None else SetParametersResult(successful=False, reason=r)
                            for r in reasons]
        return response
    return guarded


def _guard_set_atomically(callback: Callable[[Any, Any], Any]) -> Callable[[Any, Any], Any]:
    def guarded(request: Any, response: Any) -> Any:
        reason = next((r for r in map(_unknown_type, request.parameters) if r), None)
        if reason is None:
            return callback(request, response)
        response.result = SetParametersResult(successful=False, reason=reason)  # atomic: none set
        return response
    return guarded


class ClockGuard:
    """What guard_sim_clock dropped."""

    def __init__(self) -> None:
        self.dropped = 0


def guard_sim_clock(node: Node) -> ClockGuard:
    """Drop, count and log /clock messages before the epoch instead of dying of them.

    With use_sim_time, rclpy's TimeSource turns each /clock into an rclpy Time, which
    raises ValueError for a negative time (builtin_interfaces/Time.sec is signed): in
    the executor, so one such message from anyone ends every sim-time node (found by
    fuzzing). Covers the subscription made at start and one made later, when
    use_sim_time is switched on through the parameter services.
    """
    guard = ClockGuard()
    source = getattr(node, "_time_source", None)
    if source is None:
        return guard
    original = source.clock_callback

    def guarded(msg: Any) -> None:
        if msg.clock.sec < 0:
            guard.dropped += 1
            if guard.dropped == 1:
                node.get_logger().warning(f"/clock at a negative time ({msg.clock.sec} s) dropped (counted, "
                                          "logged once)")
            return
        original(msg)

    source.clock_callback = guarded
    for sub in node.subscriptions:
        if sub.callback == original:
            sub.callback = guarded
    return guard

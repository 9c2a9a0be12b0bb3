"""Hostile requests to a running node's real ``/tfs_pattern_gen/set_parameters`` service (issue 16).

The node runs as its own process (the ``tfs_pattern_gen`` executable); hypothesis
builds the request messages themselves, rcl_interfaces ParameterValue by field,
so a request can carry what rclpy's Parameter cannot: a type that does not match
the declared one, an unknown type code, a name nobody declared. Every answer is
one result per parameter, a refusal with a reason, and the node keeps serving
and publishing; the accepted values are exactly what ``get_parameters`` reads.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import rclpy
from fuzz_support import hostile_floats, hostile_ints, hostile_strings
from graph_harness import node_process, stop
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters, SetParametersAtomically
from rclpy.node import Node
from rclpy.parameter import parameter_value_to_python
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray

from tfs_pattern_gen.pattern_gen_params import ONLINE_PARAMS, SLOPE_PARAM

NODE = "/tfs_pattern_gen"
# use_sim_time stays out: switched off, the node would no longer follow the /clock of the last test.
NAMES = [*(s.name for s in ONLINE_PARAMS), SLOPE_PARAM.name, "pattern", "not_declared", ""]
SERVICE_CASES = 60  # each a service round trip; the in-process fuzz runs 200 per node
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


@st.composite
def parameter_values(draw: st.DrawFn) -> ParameterValue:
    """A ParameterValue whose type code may not match what it carries (or be no type at all)."""
    v = ParameterValue(type=draw(st.sampled_from([*range(10), 10, 42, 255])))
    v.bool_value = draw(st.booleans())
    v.integer_value = draw(hostile_ints)
    v.double_value = draw(hostile_floats)
    v.string_value = draw(hostile_strings)
    v.double_array_value = draw(st.lists(hostile_floats, max_size=6))
    v.integer_array_value = draw(st.lists(hostile_ints, max_size=4))
    v.string_array_value = draw(st.lists(hostile_strings, max_size=3))
    v.bool_array_value = draw(st.lists(st.booleans(), max_size=3))
    v.byte_array_value = [bytes([b]) for b in draw(st.binary(max_size=4))]
    return v


requests = st.lists(st.tuples(st.sampled_from(NAMES), parameter_values()), min_size=1, max_size=4)


@pytest.fixture(scope="module")
def graph(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Any]]:
    log = tmp_path_factory.mktemp("svc") / "pattern_gen.log"
    proc = node_process("tfs_pattern_gen", "use_sim_time:=true", log=log)
    rclpy.init()
    node = Node("fuzz_client")
    clients = {"set": node.create_client(SetParameters, f"{NODE}/set_parameters"),
               "atomic": node.create_client(SetParametersAtomically, f"{NODE}/set_parameters_atomically"),
               "get": node.create_client(GetParameters, f"{NODE}/get_parameters")}
    patterns: list[list[float]] = []
    node.create_subscription(Float64MultiArray, "/tfs_pattern", lambda m: patterns.append(list(m.data)), LATCHED)
    try:
        for c in clients.values():
            assert c.wait_for_service(timeout_sec=30.0), log.read_text()
        yield {"proc": proc, "node": node, "log": log, "patterns": patterns, **clients}
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        assert stop(proc) == 0, Path(log).read_text()[-3000:]  # SIGINT: it was still running, exits clean


def call(graph: dict[str, Any], client: str, request: Any) -> Any:
    assert graph["proc"].poll() is None, f"{NODE} died: {Path(graph['log']).read_text()[-3000:]}"
    future = graph[client].call_async(request)
    rclpy.spin_until_future_complete(graph["node"], future, timeout_sec=5.0)
    assert future.done(), f"no answer from {NODE}: {Path(graph['log']).read_text()[-2000:]}"
    return future.result()


def current(graph: dict[str, Any]) -> dict[str, Any]:
    names = NAMES[:-2]  # declared ones
    values = call(graph, "get", GetParameters.Request(names=names)).values
    return {n: parameter_value_to_python(v) for n, v in zip(names, values, strict=True)}


def _same(a: Any, b: Any) -> bool:
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


@settings(max_examples=SERVICE_CASES, deadline=None, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(changes=requests, atomically=st.booleans())
def test_set_parameters_service_refuses_hostile_requests_with_reasons(
        graph: dict[str, Any], changes: list[tuple[str, ParameterValue]], atomically: bool) -> None:
    before = current(graph)
    params = [ParameterMsg(name=n, value=v) for n, v in changes]
    if atomically:
        result = call(graph, "atomic", SetParametersAtomically.Request(parameters=params)).result
        results = [result]
    else:
        results = call(graph, "set", SetParameters.Request(parameters=params)).results
        assert len(results) == len(params)
    for r in results:
        assert r.successful or r.reason.strip(), "a refusal without a reason"
    after = current(graph)
    if atomically and not results[0].successful:
        assert all(_same(before[k], after[k]) for k in before), "an atomic refusal changed something"
    for (name, _value), r in zip(changes, results if not atomically else results * len(changes), strict=True):
        if name in after and r.successful and name in {s.name for s in (*ONLINE_PARAMS, SLOPE_PARAM)}:
            spec = next(s for s in (*ONLINE_PARAMS, SLOPE_PARAM) if s.name == name)
            assert spec.check(after[name]) is None, (name, after[name])
    assert graph["proc"].poll() is None, Path(graph["log"]).read_text()[-3000:]


def test_the_node_still_publishes_a_playable_pattern(graph: dict[str, Any]) -> None:
    before = len(graph["patterns"])
    ok = call(graph, "set", SetParameters.Request(parameters=[ParameterMsg(
        name="R_I", value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=0.77))])).results[0]
    assert ok.successful, ok.reason
    end = time.monotonic() + 10
    while len(graph["patterns"]) == before and time.monotonic() < end:
        rclpy.spin_once(graph["node"], timeout_sec=0.1)
    assert len(graph["patterns"]) > before and all(math.isfinite(v) for v in graph["patterns"][-1])
    assert graph["patterns"][-1][1] == 0.77  # R_I, the layout's second value


def test_a_clock_before_the_epoch_does_not_end_a_sim_time_node(graph: dict[str, Any]) -> None:
    pub = graph["node"].create_publisher(Clock, "/clock", 10)
    end = time.monotonic() + 10
    while pub.get_subscription_count() == 0 and time.monotonic() < end:
        rclpy.spin_once(graph["node"], timeout_sec=0.1)
    time.sleep(0.5)
    for sec in (-1, -(2**31), 5):  # rclpy's TimeSource raised ValueError on the first two: the node died
        msg = Clock()
        msg.clock.sec = sec
        pub.publish(msg)
        time.sleep(0.5)  # its time source keeps one message: each must be taken before the next
    assert current(graph)["R_I"] == 0.77  # still answering (and the last test's value kept)
    assert "negative time" in Path(graph["log"]).read_text()

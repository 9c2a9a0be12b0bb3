"""``tfs param get|set|list NODE [NAME] [VALUE]`` through the rcl_interfaces parameter services."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from mujoco_bridge.core.param_value import parse_cli_value

SERVICE_TIMEOUT_S = 10.0


class _ParamServices:
    """The three rcl_interfaces services ``tfs param`` uses (rclpy's AsyncParameterClient opens
    six). Every endpoint of a new participant is matched by every node of the graph, so a
    smaller one costs the walking graph less when it joins (a late command, on 2 loaded cores)."""

    def __init__(self, node: Any, target: str) -> None:
        from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters

        base = target.rstrip("/")
        self._list = node.create_client(ListParameters, f"{base}/list_parameters")
        self._get = node.create_client(GetParameters, f"{base}/get_parameters")
        self._set = node.create_client(SetParameters, f"{base}/set_parameters")

    def wait_for_services(self, timeout_sec: float) -> bool:
        return all(c.wait_for_service(timeout_sec=timeout_sec) for c in (self._list, self._get, self._set))

    def list_parameters(self) -> Any:
        from rcl_interfaces.srv import ListParameters

        return self._list.call_async(ListParameters.Request())

    def get_parameters(self, names: list[str]) -> Any:
        from rcl_interfaces.srv import GetParameters

        return self._get.call_async(GetParameters.Request(names=names))

    def set_parameters(self, parameters: list[Any]) -> Any:
        from rcl_interfaces.srv import SetParameters

        return self._set.call_async(SetParameters.Request(parameters=[p.to_parameter_msg() for p in parameters]))


def _with_client(node_name: str, body: Any) -> int:
    import rclpy

    rclpy.init()
    # No parameter services and no /rosout of its own: fewer endpoints for the graph to match.
    node = rclpy.create_node("tfs_param_cli", start_parameter_services=False, enable_rosout=False)
    try:
        client = _ParamServices(node, node_name)
        if not client.wait_for_services(timeout_sec=SERVICE_TIMEOUT_S):
            print(f"tfs param: node {node_name} not found (no parameter services)", file=sys.stderr)
            return 2

        def call(future: Any) -> Any:
            rclpy.spin_until_future_complete(node, future, timeout_sec=SERVICE_TIMEOUT_S)
            if not future.done():
                raise TimeoutError(f"{node_name} did not answer within {SERVICE_TIMEOUT_S:.0f} s")
            return future.result()

        return int(body(client, call))
    except TimeoutError as err:
        print(f"tfs param: {err}", file=sys.stderr)
        return 2
    finally:
        node.destroy_node()
        rclpy.shutdown()


def _current(client: Any, call: Any, name: str) -> tuple[bool, Any]:
    from rcl_interfaces.msg import ParameterType
    from rclpy.parameter import parameter_value_to_python

    values = call(client.get_parameters([name])).values
    if not values or values[0].type == ParameterType.PARAMETER_NOT_SET:
        return False, None
    return True, parameter_value_to_python(values[0])


def _resolve(client: Any, call: Any, node: str, name: str) -> str | None:
    """The parameter's full name: ``omega_h`` finds ``omega_h_rad_s`` when that is the only
    parameter of the node named so plus a unit suffix (names carry their units)."""
    names = list(call(client.list_parameters()).result.names)
    if name in names:
        return name
    candidates = [n for n in names if n.startswith(name + "_")]
    if len(candidates) == 1:
        print(f"({name} is {candidates[0]})", file=sys.stderr)
        return candidates[0]
    hint = f"; did you mean one of {', '.join(sorted(candidates))}?" if candidates else ""
    print(f"tfs param: {node} has no parameter {name}{hint}", file=sys.stderr)
    return None


def _get(args: argparse.Namespace) -> int:
    def body(client: Any, call: Any) -> int:
        name = _resolve(client, call, args.node, args.name)
        if name is None:
            return 1
        _found, value = _current(client, call, name)
        print(value)
        return 0

    return _with_client(args.node, body)


def _set(args: argparse.Namespace) -> int:
    from rclpy.parameter import Parameter

    def body(client: Any, call: Any) -> int:
        name = _resolve(client, call, args.node, args.name)
        if name is None:
            return 1
        _found, current = _current(client, call, name)
        value = parse_cli_value(args.value, current)
        result = call(client.set_parameters([Parameter(name, value=value)])).results[0]
        if not result.successful:
            print(f"refused: {result.reason or 'no reason given'} (kept {current})", file=sys.stderr)
            return 1
        print(f"set {args.node} {name} = {value} (was {current})")
        return 0

    return _with_client(args.node, body)


def _list(args: argparse.Namespace) -> int:
    def body(client: Any, call: Any) -> int:
        for name in sorted(call(client.list_parameters()).result.names):
            print(name)
        return 0

    return _with_client(args.node, body)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("param", help="get or set a running node's parameters")
    verbs = p.add_subparsers(dest="verb", required=True)
    g = verbs.add_parser("get", help="print a parameter's value")
    g.add_argument("node", help="node name, e.g. /mujoco_bridge")
    g.add_argument("name")
    g.set_defaults(func=_get)
    s = verbs.add_parser("set", help="set a parameter (refused values keep the old one)")
    s.add_argument("node")
    s.add_argument("name")
    s.add_argument("value", help="YAML value; nan and inf are floats")
    s.set_defaults(func=_set)
    ls = verbs.add_parser("list", help="list a node's parameters")
    ls.add_argument("node")
    ls.set_defaults(func=_list)

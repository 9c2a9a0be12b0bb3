"""A node's /diagnostics message: one named status of key-value pairs (diagnostic_msgs)."""

from __future__ import annotations

from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node


def status_array(node: Node, name: str, values: dict[str, Any], warn: bool = False,
                 message: str = "running") -> DiagnosticArray:
    """One status (WARN when ``warn``, else OK) stamped with the node's clock; values as strings."""
    status = DiagnosticStatus(level=DiagnosticStatus.WARN if warn else DiagnosticStatus.OK, name=name,
                              message=message, values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
    msg = DiagnosticArray(status=[status])
    msg.header.stamp = node.get_clock().now().to_msg()
    return msg

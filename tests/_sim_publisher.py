"""Test helper process: publishes /clock and /joint_states at 200 Hz of sim time.

Usage: python tests/_sim_publisher.py DURATION_S MIN_JOINT_SUBSCRIBERS

Waits until the recorders have subscribed (so no message is published unseen),
then steps sim time by 5 ms per ~5 ms of wall time and prints ``pub <stamp_ns>``
after each step, so the test knows how far it got when it killed the recorder.
"""

from __future__ import annotations

import sys
import time

import rclpy
from builtin_interfaces.msg import Time
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

STEP_NS = 5_000_000


def main() -> int:
    duration_s, min_subs = float(sys.argv[1]), int(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node("sim_publisher")
    clock_pub = node.create_publisher(Clock, "/clock", QoSProfile(depth=10))  # reliable
    joint_pub = node.create_publisher(
        JointState, "/joint_states", QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
    )
    deadline = time.monotonic() + 20.0
    # Each recorder has a raw /clock subscription plus its TimeSource's one.
    while joint_pub.get_subscription_count() < min_subs or clock_pub.get_subscription_count() < 2 * min_subs:
        if time.monotonic() > deadline:
            print("timeout waiting for subscribers", flush=True)
            return 1
        rclpy.spin_once(node, timeout_sec=0.05)
    time.sleep(0.3)  # let the matches settle on both sides
    print("start", flush=True)
    msg = JointState(name=["hip", "knee"], position=[0.0, 0.0])
    steps = int(duration_s * 1e9 / STEP_NS)
    t0 = time.monotonic()
    for i in range(1, steps + 1):
        stamp = Time(sec=(i * STEP_NS) // 1_000_000_000, nanosec=(i * STEP_NS) % 1_000_000_000)
        clock_pub.publish(Clock(clock=stamp))
        msg.header.stamp = stamp
        msg.position = [float(i), -float(i)]
        joint_pub.publish(msg)
        print(f"pub {i * STEP_NS}", flush=True)
        delay = t0 + i * STEP_NS / 1e9 - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())

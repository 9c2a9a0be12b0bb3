"""Test-run environment: DDS on loopback only, and a ROS domain of this run's own."""

from __future__ import annotations

import os

# Set before any test imports rclpy or starts a node process (they inherit it).
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
if "TFS_TEST_DOMAIN_ID" in os.environ:
    os.environ["ROS_DOMAIN_ID"] = os.environ["TFS_TEST_DOMAIN_ID"]
else:
    # 1..100: a different domain per run, so two test runs on one machine never cross.
    os.environ["ROS_DOMAIN_ID"] = str(1 + os.getpid() % 100)

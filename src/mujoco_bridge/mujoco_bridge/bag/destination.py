"""Can a bag be written here? Checked before tick 0, so a run never fails on its bag later.

The directory must not exist yet (rosbag2's rule), its nearest existing parent must be a
writable directory, and the free space there must hold the bag's expected size: about
``BYTES_PER_SIM_S`` per simulated second for the walking graph at 1 kHz (measured: a 10 s
``tfs walk`` bag is 31 MB), with ``MARGIN`` to spare.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from mujoco_bridge.core.errors import ConfigError

BYTES_PER_SIM_S = 3.2e6
MARGIN = 1.5


def check_bag_destination(bag_dir: Path | str, duration_s: float | None, option: str = "--bag") -> None:
    """ConfigError (one line: the option, the path, the reason) when the bag cannot be written."""
    path = Path(bag_dir)
    if path.exists():
        raise ConfigError(option, str(path), "already exists; a bag directory must be new")
    parent = path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise ConfigError(option, str(path), f"{parent} is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ConfigError(option, str(path), f"{parent} is not writable")
    if duration_s:
        need = BYTES_PER_SIM_S * duration_s * MARGIN
        free = shutil.disk_usage(parent).free
        if free < need:
            raise ConfigError(option, str(path), f"{free / 1e6:.0f} MB free under {parent}, the bag of a "
                              f"{duration_s:g} s run needs about {need / 1e6:.0f} MB")

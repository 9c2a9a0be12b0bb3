"""Policy files of the learning agents: the CMAC's weights and owners with a YAML header, one .npz."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml

from tfs_learning.core.cmac import Cmac


def save_policy(path: Path | str, q: Cmac, header: dict[str, Any]) -> None:
    np.savez_compressed(Path(path), weights=q.weights, owner=q.owner, collisions=np.array(q.collisions),
                        header=np.array(yaml.safe_dump(header, sort_keys=False)))


def read_policy(path: Path | str) -> tuple[Any, dict[str, Any]]:
    """(header, CMAC state for ``Cmac.load_state_dict``); ValueError naming the file when it is
    missing or corrupt."""
    p = Path(path)
    try:
        with np.load(p, allow_pickle=False) as data:
            header = yaml.safe_load(str(data["header"]))
            state = {"weights": data["weights"], "owner": data["owner"], "collisions": int(data["collisions"])}
    except (OSError, ValueError, KeyError, yaml.YAMLError) as err:
        raise ValueError(f"policy {p}: cannot read it ({err})") from err
    return header, state

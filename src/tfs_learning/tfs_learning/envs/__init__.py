"""The learning tasks as Gymnasium environments (``gymnasium.make("tfs/StridePush-v0")``)."""

from __future__ import annotations

import gymnasium

gymnasium.register(id="tfs/StridePush-v0", entry_point="tfs_learning.envs.stride_push:StridePushEnv")

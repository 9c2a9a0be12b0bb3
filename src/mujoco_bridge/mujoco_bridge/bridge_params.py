"""Parameters of /mujoco_bridge (one table: the node, the README and tests use it)."""

from __future__ import annotations

from mujoco_bridge.core.param_spec import ParamSpec

BRIDGE_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("robot", "nusbip", "robot name (shipped) or path to a robot YAML", read_only=True),
    ParamSpec("terrain", "flat", "flat | slope:DEG | profile:DEG@X,...", read_only=True),
    ParamSpec("control_rate_hz", 1000.0, "control tick rate", "Hz", 10.0, 10000.0, read_only=True),
    ParamSpec("physics_timestep_s", 0.0005, "MuJoCo timestep", "s", 1e-5, 0.01, read_only=True),
    ParamSpec("mode", "lockstep", "lockstep: step on each tick's command; realtime: free-running",
              choices=("lockstep", "realtime"), read_only=True),
    ParamSpec("duration_s", 0.0, "stop stepping and exit after this sim time (0: run forever)", "s", 0.0, 1e6),
    ParamSpec("stop_on_fall", True,
              "end the run at a fall, as an in-process episode does (mujoco_bridge.core.episode_end; ground "
              "truth, checked every 5 ticks)"),
    ParamSpec("lockstep_deadline_s", 0.1,
              "wall time to wait for a tick's command before reporting it late and re-sending the state",
              "s", 0.001, 60.0),
    ParamSpec("ground_truth_decimation", 1, "publish ground truth every N ticks", "ticks", 1, 1000),
    ParamSpec("pushes", "", "scripted pushes on the trunk: START_S:END_S:FORCE_N[,...] (sim time)",
              read_only=True),
    ParamSpec("start_wait_s", 10.0,
              "wall time to wait at start for subscribers, the controller and the recorder (wait_for_node)",
              "s", 0.0, 120.0, read_only=True),
    ParamSpec("wait_for_node", "recorder",
              "before tick 0, wait (up to start_wait_s) until this node subscribes to every published topic; "
              "empty: do not wait for it", read_only=True),
    ParamSpec("wait_for_topics", "",
              "before tick 0, wait (up to start_wait_s) until each of these topics has a publisher (comma-separated; "
              "a learner's topic, which it advertises once it is connected); empty: none", read_only=True),
)

"""Parameters of /tfs_pattern_gen. Start values of the online ones come from the pattern file."""

from __future__ import annotations

from mujoco_bridge.core.param_spec import ParamSpec
from tfs_pattern_gen.core.frontal import MAX_PHI_M_S

PATTERN_FILE_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("pattern", "x_sym", "pattern name (shipped) or path to a pattern YAML", read_only=True),
)

# Online (thesis ch. 5): changed at once, phase kept (tfs_pattern_gen.core.tfs, "Online changes").
# NaN defaults mean "the pattern file's value"; they are replaced before declaring.
ONLINE_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("omega_h_rad_s", 4.36, "stride frequency omega_h (step period pi/omega_h)", "rad/s", 1.0, 12.0),
    ParamSpec("R_I", 1.0, "stance-leg amplitude scale (step length)", "", 0.1, 2.0),
    ParamSpec("R_II", 1.0, "swing-leg amplitude scale (step length)", "", 0.1, 2.0),
    ParamSpec("c_h_rad", 0.0, "hip offset c_h (posture, slopes)", "rad", -0.8, 0.8),
    ParamSpec("c_k_rad", 0.0, "knee lock angle c_k (posture, slopes)", "rad", 0.0, 1.2),
    ParamSpec("frontal_r", 1.0, "frontal (lateral) TFS amplitude scale, eqs 6.8/6.10 (3D robots)", "", 0.0, 3.0),
    ParamSpec("frontal_c_rad", 0.0, "frontal TFS offset, eqs 6.8/6.10 (3D robots)", "rad", -0.5, 0.5),
)

# Online too, but no pattern parameter (TfsPattern plays it, /tfs_pattern carries it): the
# terrain slope the swing sole follows, set by /tfs_supervisor's slope adaptation (5.3).
# Not among ONLINE_PARAMS, which scenarios change (and in-process runs apply as pattern changes).
SLOPE_PARAM = ParamSpec("slope_rad", 0.0, "terrain slope the swing sole follows (5.3; default: the pattern "
                        "file's)", "rad", -0.35, 0.35)

# The frontal parameter a balance learner owns (/tfs_balance_agent sets one a step, 6.3-7.2), 3D
# patterns only, each for the form it belongs to: c1 of eq 6.11 (R1 from continuity, c2 and R2
# kept) and phi of the damping reference (eq 7.1). Default: the pattern file's. Not among
# ONLINE_PARAMS: in-process runs set them through the agent's hook, not as pattern changes.
BALANCE_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("frontal_c1_rad", 0.0, "eq 6.11's first-half offset c1 (strategy 1; R1 from continuity; patterns "
              "with eq 6.11's two halves)", "rad", -0.5, 0.5),
    ParamSpec("frontal_phi_m_s", 0.0, "the damping reference's lateral velocity phi (strategy 2, eq 7.1; damping "
              "patterns)", "m/s", -MAX_PHI_M_S, MAX_PHI_M_S),
)

# Online too: the basic pattern (variable-speed walking, thesis 6.4, 7.3; /tfs_balance_agent sets it at
# a speed stage's touch-down). Its chromosome and frontal reference replace the walk's; the online
# parameters keep their values unless the same call sets them (the agent sends the new file's).
# Default: the start file (``pattern``).
BASIC_PATTERN_PARAM = ParamSpec("basic_pattern", "", "the basic pattern walked (name or path; same kind, 3D or "
                                "planar, as the start file; default: pattern)")

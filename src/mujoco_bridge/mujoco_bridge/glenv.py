"""Choosing MuJoCo's OpenGL backend before mujoco is first imported.

MuJoCo binds its GL backend (``MUJOCO_GL``: glfw, egl or osmesa) once, when
``import mujoco`` runs; setting the variable later has no effect. ``tfs``
imports every command module (several import mujoco) before it knows which
command runs, so the choice is made here, first thing in ``tfs``'s main.
Without a display, glfw cannot make a context, so a headless backend is picked
by which library loads: EGL (libegl1 + Mesa or a GPU driver), then OSMesa
(libosmesa6). Whether it can really make a context is checked only where a
context is needed (``tfs render``, in a child process), because that check
costs the import of mujoco and a GL init: too much for every ``tfs`` call.
"""

from __future__ import annotations

import ctypes
import os
import sys
from collections.abc import MutableMapping

# The libraries mujoco.egl / mujoco.osmesa load (through PyOpenGL), in order of preference.
HEADLESS_LIBRARIES: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("egl", ("libEGL.so.1", "libEGL.so")),
    ("osmesa", ("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so")),
)

#: Set by ``tfs`` when it chose MUJOCO_GL itself (a user's own choice is never changed).
CHOSEN_ENV = "TFS_MUJOCO_GL_CHOSEN"


def _loads(library: str) -> bool:
    try:
        ctypes.CDLL(library)
    except OSError:
        return False
    return True


def headless_candidates() -> list[str]:
    """Headless backends whose library loads here, best first."""
    return [name for name, libs in HEADLESS_LIBRARIES if any(_loads(lib) for lib in libs)]


def unusable_choice(environ: MutableMapping[str, str] | None = None) -> str | None:
    """Why the caller's MUJOCO_GL cannot even be imported (its library does not load), or None.

    ``import mujoco`` with such a value fails inside PyOpenGL with an AttributeError."""
    env = os.environ if environ is None else environ
    chosen = env.get("MUJOCO_GL", "").lower().strip()
    libs = dict(HEADLESS_LIBRARIES).get(chosen)
    if libs is None or any(_loads(lib) for lib in libs):
        return None
    return f"MUJOCO_GL={chosen} but none of {', '.join(libs)} loads (install it, or unset MUJOCO_GL)"


def ensure_gl_backend(environ: MutableMapping[str, str] | None = None) -> str | None:
    """Set MUJOCO_GL (and PYOPENGL_PLATFORM) to a headless backend when there is no display.

    Returns the backend in effect (None: MuJoCo's default, glfw). A value the
    caller set is kept; so is the default when a display is available. Must run
    before the first ``import mujoco`` of the process to have any effect.
    """
    env = os.environ if environ is None else environ
    if env.get("MUJOCO_GL"):
        return env["MUJOCO_GL"]
    if "mujoco" in sys.modules or env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"):
        return None  # too late to choose, or glfw has a display to work with
    candidates = headless_candidates()
    if not candidates:
        return None  # nothing will render; tfs render says so in one line
    env["MUJOCO_GL"] = candidates[0]
    env.setdefault("PYOPENGL_PLATFORM", candidates[0])
    env[CHOSEN_ENV] = candidates[0]
    return candidates[0]

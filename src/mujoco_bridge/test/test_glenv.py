"""MUJOCO_GL is chosen before mujoco is imported, and only when nobody else chose."""

from __future__ import annotations

import os
import subprocess
import sys

from mujoco_bridge.glenv import CHOSEN_ENV, ensure_gl_backend, headless_candidates, unusable_choice


def test_a_callers_choice_and_a_display_are_kept() -> None:
    assert ensure_gl_backend({"MUJOCO_GL": "glfw"}) == "glfw"
    env = {"DISPLAY": ":0"}
    assert ensure_gl_backend(env) is None and "MUJOCO_GL" not in env


def test_tfs_sets_the_backend_before_mujoco_is_imported() -> None:
    # A fresh interpreter: main() runs ensure_gl_backend, then imports the command modules (mujoco).
    code = ("import sys, os; from mujoco_bridge.cli import main; sys.argv = ['tfs', 'bag', '--help'];\n"
            "try:\n    main.main()\nexcept SystemExit:\n    pass\n"
            "import mujoco.rendering.classic.gl_context as g; print(os.environ.get('MUJOCO_GL'), g._MUJOCO_GL)")
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY",
                                                            "WAYLAND_DISPLAY", CHOSEN_ENV)}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert out.returncode == 0, out.stderr
    chosen, bound = out.stdout.split()[-2:]
    expected = headless_candidates()[0] if headless_candidates() else "None"
    assert chosen == expected and bound == (expected if expected != "None" else "")  # what mujoco bound


def test_a_backend_whose_library_is_missing_is_named() -> None:
    assert unusable_choice({"MUJOCO_GL": "glfw"}) is None
    problem = unusable_choice({"MUJOCO_GL": "osmesa"})
    assert (problem is None) == ("osmesa" in headless_candidates())

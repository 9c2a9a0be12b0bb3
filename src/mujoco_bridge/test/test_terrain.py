"""Terrain spec parsing, heights and slopes, and the MJCF ground matching them."""

from __future__ import annotations

import itertools
import math

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mujoco_bridge.core.errors import ConfigError
from mujoco_bridge.core.mjcf import build_model
from mujoco_bridge.core.robot import load_robot
from mujoco_bridge.core.terrain import Terrain, parse_terrain

TAN10 = math.tan(math.radians(10))
TAN5 = math.tan(math.radians(5))


def test_flat() -> None:
    t = parse_terrain("flat")
    assert t.name == "flat"
    assert t.height_at(-7.0) == 0.0 and t.height_at(3.0) == 0.0
    assert t.slope_at(1.0) == 0.0


@pytest.mark.parametrize(("deg", "name"), [(10, "slope10"), (-10, "slope-10"), (2.5, "slope2p5")])
def test_slope_plane_through_origin(deg: float, name: str) -> None:
    t = parse_terrain(f"slope:{deg}")
    assert t.name == name
    assert t.height_at(0.0) == 0.0
    assert t.height_at(2.0) == pytest.approx(2.0 * math.tan(math.radians(deg)))
    assert t.height_at(-1.0) == pytest.approx(-math.tan(math.radians(deg)))
    assert t.slope_at(-3.0) == pytest.approx(math.radians(deg))


def test_profile_example() -> None:
    t = parse_terrain("profile:0@0,10@2,5@4,15@6")
    assert t.name == "profile"
    assert t.breakpoints[1] == pytest.approx((2.0, math.radians(10)))
    assert t.height_at(-5.0) == 0.0  # the first segment extends backwards
    assert t.height_at(2.0) == pytest.approx(0.0)
    assert t.height_at(4.0) == pytest.approx(2 * TAN10)
    assert t.height_at(6.0) == pytest.approx(2 * TAN10 + 2 * TAN5)
    assert t.height_at(7.0) == pytest.approx(2 * TAN10 + 2 * TAN5 + math.tan(math.radians(15)))
    assert t.slope_at(-1.0) == 0.0
    assert t.slope_at(3.0) == pytest.approx(math.radians(10))
    assert t.slope_at(2.0) == pytest.approx(math.radians(10))  # a breakpoint starts its segment
    assert t.slope_at(100.0) == pytest.approx(math.radians(15))


def test_profile_height_zero_at_origin_even_if_first_x_is_not_zero() -> None:
    t = parse_terrain("profile:10@-1,0@1")
    assert t.height_at(0.0) == 0.0
    assert t.height_at(1.0) == pytest.approx(TAN10)
    assert t.height_at(5.0) == pytest.approx(TAN10)
    assert t.height_at(-2.0) == pytest.approx(-2 * TAN10)


@pytest.mark.parametrize(
    ("spec", "field"),
    [
        ("", "spec"),
        ("hill", "spec"),
        ("slope", "spec"),
        ("slope:", "slope"),
        ("slope:abc", "slope"),
        ("slope:45", "slope"),
        ("slope:-50", "slope"),
        ("slope:nan", "slope"),
        ("profile:", "profile[0]"),
        ("profile:10", "profile[0]"),
        ("profile:0@0,10@x", "profile[1].x"),
        ("profile:0@0,10@0", "profile[1].x"),
        ("profile:0@1,10@0.5", "profile[1].x"),
        ("profile:0@0,50@1", "profile[1].deg"),
        ("profile:0@0,10@inf", "profile[1].x"),
    ],
)
def test_parse_errors(spec: str, field: str) -> None:
    with pytest.raises(ConfigError) as info:
        parse_terrain(spec)
    assert info.value.source == "--terrain"
    assert info.value.field == field
    assert str(info.value).startswith(f"--terrain: {field}: ")
    assert "\n" not in str(info.value)


profiles = st.lists(st.tuples(st.floats(-44.0, 44.0), st.floats(0.05, 5.0)), min_size=1, max_size=8).map(
    # (deg, gap) pairs -> a spec with increasing X starting at a random offset
    lambda items: (
        "profile:"
        + ",".join(
            f"{deg:.3f}@{sum(g for _, g in items[: i + 1]) - 3.0:.3f}" for i, (deg, _) in enumerate(items)
        )
    )
)


@settings(max_examples=60, deadline=None, database=None)  # no .hypothesis/ in the tree
@given(profiles)
def test_height_continuous_on_random_profiles(spec: str) -> None:
    t = parse_terrain(spec)
    assert t.height_at(0.0) == pytest.approx(0.0, abs=1e-12)
    eps = 1e-7
    for x, _ in t.breakpoints:
        left, right = t.height_at(x - eps), t.height_at(x + eps)
        assert abs(left - t.height_at(x)) < 1e-6
        assert abs(right - t.height_at(x)) < 1e-6
    # Piecewise linear: the height difference over a segment is tan(slope) * length.
    for (x0, s0), (x1, _) in itertools.pairwise(t.breakpoints):
        assert t.height_at(x1) - t.height_at(x0) == pytest.approx(math.tan(s0) * (x1 - x0), abs=1e-9)


def test_terrain_rejects_unsorted_breakpoints() -> None:
    with pytest.raises(ValueError):
        Terrain(spec="x", breakpoints=((1.0, 0.0), (0.0, 0.1)))


@pytest.mark.parametrize("spec", ["slope:10", "profile:0@0,10@2,5@4,15@6", "profile:-15@-1,20@0.5,-5@1"])
def test_mjcf_ground_surface_matches_height_at(spec: str) -> None:
    """Ray-cast the compiled ground: its surface is height_at, breakpoints included."""
    terrain = parse_terrain(spec)
    model = build_model(load_robot("nusbip"), terrain)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geomid = np.zeros(1, dtype=np.int32)
    xs = [-4.0, -1.0, 1.3, 3.0, 5.5, 8.0] + [x for x, _ in terrain.breakpoints]
    for x in xs:
        # y = 1.5 m: beside the robot, still on the ground (half-width 2 m).
        start = np.array([x, 1.5, terrain.height_at(x) + 10.0])
        dist = mujoco.mj_ray(model, data, start, np.array([0.0, 0.0, -1.0]), None, 1, -1, geomid)
        assert dist > 0, f"no ground hit at x={x}"
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, int(geomid[0]))
        assert name.startswith("ground")
        assert start[2] - dist == pytest.approx(terrain.height_at(x), abs=1e-6)

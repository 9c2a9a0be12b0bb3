"""Hypothesis-generated robot, pattern, terrain and scenario inputs at the CLI (issue 16, "Fuzzing").

Each case goes through the real entry point, ``mujoco_bridge.cli.main.main``, as
``tfs walk ... --duration 0.01`` (a file that loads runs 10 ticks in-process). A
case either runs (exit 0 or 1, a summary and the bag printed) or is refused with
exit 2 and one line, ``tfs: error: SOURCE: FIELD: REASON``, SOURCE naming the file
(or the option). An exception escaping ``main`` is a traceback for the user and
fails the test; so does a catch-all one-liner (``--debug``): each kind of bad
input must be named by its loader. A handful of cases go through ``.venv/bin/tfs``.
"""

from __future__ import annotations

import copy
import itertools
import math
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from fuzz_support import CASES
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from mujoco_bridge.cli.main import main
from mujoco_bridge.core.robot import ROBOTS_DIR
from mujoco_bridge.core.scenario import workspace_dir
from tfs_pattern_gen.core.pattern_file import PATTERNS_DIR

FILE_FUZZ = settings(max_examples=CASES, deadline=None, database=None,
                     suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
ROBOT = yaml.safe_load((ROBOTS_DIR / "nusbip.yaml").read_text())
PATTERN = yaml.safe_load((PATTERNS_DIR / "x_sym.yaml").read_text())
# The main job's scenario plus what else a scenario holds, all within the 10 ticks a case runs.
# (No step_length_m: method 2's look-up table alone takes seconds to build, and a case must be cheap.)
SCENARIO = {
    **yaml.safe_load((workspace_dir() / "scenarios" / "walk.yaml").read_text()),
    "description": "fuzz base",
    "pushes": [{"start_s": 0.0, "end_s": 0.005, "force_n": 10.0}, "0.005:0.008:-10"],
    "parameter_changes": [
        {"t_s": 0.0, "node": "/tfs_supervisor", "name": "step_scale_at", "value": "touchdown"},
        {"t_s": 0.002, "node": "/tfs_supervisor", "name": "step_scale", "value": 0.9},
        {"t_s": 0.004, "node": "/tfs_pattern_gen", "name": "R_I", "value": 0.95},
    ],
    "supervisor": True,
}
_counter = itertools.count()

# --- generated content ------------------------------------------------------------------------

scalars = st.one_of(
    st.none(), st.booleans(),
    st.sampled_from([math.nan, math.inf, -math.inf, 0, -1, 0.0, -0.5, 1e308, -1e308, 10**400, -(10**400),
                     "", "nan", "1.0", "x_sym", "nusbip", "flat", "slope:5", "a" * 5000, "2001-12-14"]),
    st.integers(), st.floats(), st.text(max_size=20),
)
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(st.text(max_size=8), inner, max_size=3)),
                      max_leaves=8)


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every dotted path (dict keys, list indices) below ``doc``."""
    out: list[tuple[Any, ...]] = []
    items = doc.items() if isinstance(doc, dict) else enumerate(doc) if isinstance(doc, list) else ()
    for k, v in items:
        out.append((*prefix, k))
        out.extend(_paths(v, (*prefix, k)))
    return out


def _parent(doc: Any, path: tuple[Any, ...]) -> Any:
    for k in path[:-1]:
        doc = doc[k]
    return doc


@st.composite
def mutated(draw: st.DrawFn, base: dict[str, Any]) -> str:
    """YAML text: ``base`` with 1-3 wrong fields, types or values, or broken YAML, or not even UTF-8."""
    kind = draw(st.sampled_from(["fields"] * 6 + ["numbers", "text", "bytes", "root"]))
    if kind == "bytes":
        return draw(st.binary(max_size=200)).decode("latin-1")  # written as bytes by the caller
    if kind == "root":
        return yaml.safe_dump(draw(values))
    doc = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _parent(doc, path)
        if kind == "numbers":  # plausible-looking numbers: the file may well load and run
            if isinstance(parent[path[-1]], int | float) and not isinstance(parent[path[-1]], bool):
                parent[path[-1]] = draw(st.sampled_from([0.0, -1.0, 1e-9, 1e6, 1e12]) |
                                        st.floats(-2.0, 2.0)) * (1 if draw(st.booleans()) else parent[path[-1]])
            continue
        op = draw(st.sampled_from(["replace", "replace", "delete", "add"]))
        if op == "replace":
            parent[path[-1]] = draw(values)
        elif op == "delete":
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=10))] = draw(values)
        else:
            parent.append(draw(values))
    text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)
    if kind == "text":  # a broken character or a cut somewhere: mostly invalid YAML
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.sampled_from(["", ":", "{", "[", "]", "\t", "&", "*x", "!!python/name:os",
                                                 "'", '"', "%", "@", "`", "\n  - ", "? ",
                                                 " 2001-02-30", " !!float x", " !!int 0x"])) + \
            (text[at:] if draw(st.booleans()) else "")
    return text


def terrain_specs() -> st.SearchStrategy[str]:
    number = st.one_of(st.floats(-60, 60).map(repr), st.sampled_from(["nan", "inf", "-inf", "1e400", "", "x",
                                                                      "44.99", "45", "0", "-0", "1e30", "-1e30",
                                                                      "1000", "1000.0001", "1e-9"]))
    item = st.tuples(number, st.sampled_from(["@", "", "@@"]), number).map("".join)
    return st.one_of(
        st.sampled_from(["flat", "Flat", " flat ", "slope", "slope:", "profile:", "profile", ":", ""]),
        number.map(lambda n: f"slope:{n}"),
        st.lists(item, min_size=1, max_size=6).map(lambda xs: "profile:" + ",".join(xs)),
        st.text(max_size=30),
    )


# --- running and judging ---------------------------------------------------------------------

def _write(directory: Path, name: str, text: str) -> Path:
    path = directory / f"{next(_counter)}_{name}"
    path.write_bytes(text.encode("latin-1") if text and not _is_text(text) else text.encode("utf-8"))
    return path


def _is_text(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def run_walk(capsys: pytest.CaptureFixture[str], tmp: Path, *args: str) -> tuple[int, str, str]:
    """``tfs walk ARGS --duration 0.01`` in-process: (exit status, stdout, stderr)."""
    capsys.readouterr()
    bag = tmp / f"bag{next(_counter)}"
    rc = main(["walk", *args, "--duration", "0.01", "--bag", str(bag)])  # an exception here: a traceback
    out, err = capsys.readouterr()
    return rc, out, err


def judge(rc: int, out: str, err: str, sources: tuple[str, ...], fuzzed: bool = True) -> str | None:
    """Assert the CLI contract; return the refusal's field (None: it ran)."""
    if fuzzed:
        event("ran" if rc != 2 else "refused")  # the share of each, with --hypothesis-show-statistics
    if rc != 2:
        assert rc in (0, 1), (rc, out, err)
        assert "bag: " in out, (rc, out, err)  # it ran: a summary from the bag
        assert "Traceback" not in err and "--debug" not in err, err
        return None
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    line = lines[0]
    assert "--debug" not in line, f"caught by the catch-all, not by a loader: {line}"
    prefix = next((f"tfs: error: {s}: " for s in sources if line.startswith(f"tfs: error: {s}: ")), None)
    assert prefix is not None, f"does not name {sources}: {line}"
    field, sep, reason = line[len(prefix):].partition(": ")
    assert sep and field.strip() and reason.strip(), f"no FIELD: REASON in {line}"
    return field


@FILE_FUZZ
@given(text=mutated(ROBOT))
def test_fuzzed_robot_files(text: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = _write(tmp_path, "robot.yaml", text)
    judge(*run_walk(capsys, tmp_path, "--robot", str(path)), sources=(str(path),))


@FILE_FUZZ
@given(text=mutated(PATTERN))
def test_fuzzed_pattern_files(text: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = _write(tmp_path, "pattern.yaml", text)
    judge(*run_walk(capsys, tmp_path, "--pattern", str(path)), sources=(str(path),))


@FILE_FUZZ
@given(text=mutated(SCENARIO))
def test_fuzzed_scenario_files(text: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = _write(tmp_path, "scenario.yaml", text)
    # A robot or pattern named by the scenario but missing is reported by its own loader, naming that file.
    named = [str(ROBOTS_DIR), str(PATTERNS_DIR)]
    rc, out, err = run_walk(capsys, tmp_path, str(path))
    refs = tuple(m.group(0) for m in re.finditer(r"tfs: error: (\S+?\.yaml)", err)
                 if any(m.group(1).startswith(d) for d in named))
    judge(rc, out, err, sources=(str(path), *(r.removeprefix("tfs: error: ") for r in refs)))


@FILE_FUZZ
@given(spec=terrain_specs())
def test_fuzzed_terrain_option(spec: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    judge(*run_walk(capsys, tmp_path, f"--terrain={spec}"), sources=("--terrain",))


@FILE_FUZZ
@given(terrain=st.one_of(terrain_specs(), values))
def test_fuzzed_terrain_in_scenario_files(terrain: Any, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = _write(tmp_path, "scenario.yaml", yaml.safe_dump({"name": "t", "terrain": terrain, "v0_mps": 0.8}))
    field = judge(*run_walk(capsys, tmp_path, str(path)), sources=(str(path),))
    assert field in (None, "terrain"), field


CLI_CASES = [
    ("robot", "--robot", "name: x\ntrunk: {mass_kg: [1]}\n"),
    ("robot", "--robot", "trunk: [unclosed\n"),
    ("pattern", "--pattern", "chromosome: 5\nomega_h_rad_s: 4\n"),
    ("pattern", "--pattern", "\xff\xfe not utf-8"),
    ("scenario", "", "pushes: 5\n"),
    ("scenario", "", "terrain: slope:nan\n"),
    ("scenario", "", "name: s\nduration_s: 2001-02-30\n"),
    ("robot", "--robot", "name: x\ntrunk: {mass_kg: !!float heavy}\n"),
]


@pytest.mark.parametrize(("kind", "option", "text"), CLI_CASES)
def test_bad_files_through_the_tfs_executable(kind: str, option: str, text: str, tmp_path: Path) -> None:
    path = tmp_path / f"{kind}.yaml"
    path.write_bytes(text.encode("latin-1"))
    tfs = Path(sys.executable).parent / "tfs"
    args = [option, str(path)] if option else [str(path)]
    r = subprocess.run([str(tfs), "walk", *args, "--duration", "0.01", "--bag", str(tmp_path / "bag")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, (r.stdout, r.stderr)
    judge(r.returncode, r.stdout, r.stderr, sources=(str(path),), fuzzed=False)

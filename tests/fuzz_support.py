"""Hypothesis strategies and checks shared by the fuzz tests (issue 16, "Fuzzing").

Parameter values are the hostile ones a user or a buggy node can send through
``set_parameters``: NaN, +-inf, huge numbers, every wrong type, empty and very
long strings and arrays. ``check_set`` applies one and asserts the contract of
every project node: an accepted value is stored, a refusal carries a reason
and keeps the old value.
"""

from __future__ import annotations

import array
import math
import os
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeVar

import rclpy
from hypothesis import settings
from hypothesis import strategies as st
from rclpy.node import Node
from rclpy.parameter import Parameter

# Generated cases per node and per file kind: 200 in CI (issue 16 acceptance); more for a deeper local run.
CASES = int(os.environ.get("TFS_FUZZ_CASES", "200"))
FUZZ = settings(max_examples=CASES, deadline=None, database=None)  # no .hypothesis/ in the tree

INT64_MAX = 2**63 - 1

hostile_floats = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, -0.0, 0.0, 1e9, -1e9]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-10.0, 10.0),  # near the ranges, so some values are accepted
)
hostile_ints = st.one_of(
    st.sampled_from([0, -1, 1, INT64_MAX, -INT64_MAX - 1, 10**12]),
    st.integers(-INT64_MAX - 1, INT64_MAX),
    st.integers(-5, 60),
)
hostile_strings = st.one_of(
    st.sampled_from(["", " ", "nan", "inf", "1e9", "lockstep", "realtime", "walk", "stand", "touchdown",
                     "midstance", "x_sym", "nusbip", "\x00", "a" * 100_000, "../../etc/passwd", "{changes: [}"]),
    st.text(max_size=50),
)


# A bare [] is a BYTE_ARRAY to rclpy; these stand for an empty array of the given type.
EMPTY_ARRAYS = (Parameter.Type.DOUBLE_ARRAY, Parameter.Type.INTEGER_ARRAY, Parameter.Type.STRING_ARRAY,
                Parameter.Type.BOOL_ARRAY)


def to_parameter(name: str, value: Any) -> Parameter:
    if isinstance(value, Parameter.Type):
        return Parameter(name, value, [])
    return Parameter(name, value=value)


def plain(value: Any) -> Any:
    """The value a node stores for ``value`` (an EMPTY_ARRAYS entry: [])."""
    return [] if isinstance(value, Parameter.Type) else value


def hostile_values() -> st.SearchStrategy[Any]:
    """Any value a parameter message can carry (homogeneous arrays only, as on the wire); None: NOT_SET."""
    return st.one_of(
        hostile_floats,
        hostile_ints,
        st.booleans(),
        hostile_strings,
        st.none(),
        st.lists(hostile_floats, max_size=20),
        st.lists(st.floats(-1.0, 1.0), min_size=1000, max_size=1000),  # a very long array
        st.lists(hostile_ints, max_size=20),
        st.lists(st.booleans(), max_size=5),
        st.lists(hostile_strings, max_size=5),
        st.binary(max_size=20).map(lambda b: [bytes([c]) for c in b]),  # byte array
        st.sampled_from(EMPTY_ARRAYS),  # an empty array of each type
    )


def same(a: Any, b: Any) -> bool:
    """Equality with NaN equal to NaN (an old value is compared with itself)."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, list | tuple | array.array) and isinstance(b, list | tuple | array.array):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def value_of(node: Node, name: str) -> Any:
    """The stored value (get_parameter raises for a declared-but-unset statically typed one)."""
    p = node._parameters.get(name)
    return None if p is None else p.value


def values_of(node: Node) -> dict[str, Any]:
    return {name: value_of(node, name) for name in node._parameters}


def check_set(node: Node, changes: Sequence[tuple[str, Any]], atomically: bool = False,
              valid: Callable[[str, Any], str | None] | None = None) -> list[bool]:
    """Set ``changes`` on ``node`` (one by one, or in one atomic call) and assert the contract.

    ``valid(name, value)``: the node's own rule (None = acceptable); an accepted value must pass it.
    Returns which sets were accepted.
    """
    params = [to_parameter(name, value) for name, value in changes]
    changes = [(name, plain(value)) for name, value in changes]
    if atomically:
        before = values_of(node)
        result = node.set_parameters_atomically(params)
        after = values_of(node)
        if result.successful:
            final = dict(changes)  # a name set twice in one call ends at its last value
            for name, value in changes:
                assert same(after[name], final[name]), (name, final[name], after[name])
                if valid is not None:
                    assert valid(name, value) is None, (name, value, "accepted but invalid")
        else:
            assert result.reason.strip(), f"refusal of {changes} without a reason"
            assert all(same(before[k], after[k]) for k in before), "an atomic refusal changed a value"
        return [bool(result.successful)] * len(changes)
    accepted = []
    for param, (name, value) in zip(params, changes, strict=True):
        old = value_of(node, name)
        (result,) = node.set_parameters([param])
        new = value_of(node, name)
        if result.successful:
            assert same(new, value), (name, value, new)
            if valid is not None:
                assert valid(name, value) is None, (name, value, "accepted but invalid")
        else:
            assert result.reason.strip(), f"refusal of {name}={value!r} without a reason"
            assert same(new, old), f"{name}: refused, yet changed from {old!r} to {new!r}"
        accepted.append(bool(result.successful))
    return accepted


def param_changes(names: Sequence[str], max_size: int = 4) -> st.SearchStrategy[list[tuple[str, Any]]]:
    """1..max_size (declared name, hostile value) pairs."""
    return st.lists(st.tuples(st.sampled_from(list(names)), hostile_values()), min_size=1, max_size=max_size)


N = TypeVar("N", bound=Node)


def running_node(make: Callable[[], N], args: Sequence[str] = ()) -> Iterator[N]:
    """A module fixture's body: rclpy with ``args``, the node ``make()`` builds, torn down after."""
    rclpy.init(args=list(args))
    made = make()
    try:
        yield made
    finally:
        made.destroy_node()
        rclpy.try_shutdown()

"""Building blocks of the fuzz harness (``tests/test_fuzz_*.py``): the lines
it plans, the sandbox and trajectory fixtures, and hypothesis strategies for
hostile floats, integers, junk values and vectors."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from fuzz_harness import START_DEG, cheap_scenario
from hypothesis import strategies as st

END_DEG = [0.0, 0.44, 0.48, 30.0, 60.0, 60.0]
START = [*START_DEG[:3], *np.radians(START_DEG[3:]).tolist()]
END = [*END_DEG[:3], *np.radians(END_DEG[3:]).tolist()]
#: A 2 cm line: planned in a few tens of milliseconds, so that accepted cases stay cheap.
SHORT_END = [-0.12, 0.56, 0.39, 0.0, math.pi / 2, math.pi / 2]


def cheap_mapping() -> dict[str, Any]:
    import tomllib

    return tomllib.loads(cheap_scenario())


# ----------------------------------------------------------------------------- building blocks

EDGE_FLOATS = [
    0.0,
    -0.0,
    5e-324,
    1e-300,
    -1e-300,
    1e-12,
    1e-6,
    1e-3,
    -1e-3,
    1.0,
    -1.0,
    1e6,
    1e300,
    -1e300,
    1.7976931348623157e308,
    float("nan"),
    float("inf"),
    -float("inf"),
]
any_float = st.one_of(st.sampled_from(EDGE_FLOATS), st.floats(allow_nan=True, allow_infinity=True))
huge_int = st.one_of(st.sampled_from([0, -1, 2**63, -(2**63) - 1, 10**12, 10**400]), st.integers())
scalar_junk = st.one_of(
    st.none(),
    st.booleans(),
    any_float,
    huge_int,
    st.text(max_size=12),
    st.binary(max_size=8),
    st.just(object()),
    st.just(np.float32(1.5)),
    st.just(np.int64(3)),
    st.just(np.bool_(True)),
)
junk = st.recursive(
    scalar_junk,
    lambda inner: st.one_of(
        st.lists(inner, max_size=7), st.dictionaries(st.text(max_size=6), inner, max_size=4), st.tuples(inner)
    ),
    max_leaves=12,
)


def vec(n: int, base: list[float] | None = None) -> st.SearchStrategy[Any]:
    """An n-vector: mostly a valid one with one entry spoiled, sometimes junk of any shape."""
    good = base or [0.1] * n
    spoiled = st.tuples(st.integers(0, n - 1), any_float).map(
        lambda t: [*good[: t[0]], t[1], *good[t[0] + 1 :]]
    )
    arrays = st.sampled_from(
        [np.zeros(n + 1), np.zeros((2, n)), np.array(["a"] * n), np.full(n, np.nan), np.array(good)]
    )
    return st.one_of(spoiled, arrays, junk, st.lists(any_float, min_size=n, max_size=n))

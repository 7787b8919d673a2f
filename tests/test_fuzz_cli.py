"""The fuzz harness: families 7 and 10 (the argument parser, bad values silently accepted). The harness and how it judges a case:
:mod:`fuzz_blocks`.
"""

from __future__ import annotations

import math

import numpy as np
from fuzz_blocks import END_DEG
from fuzz_harness import SHORT_END_DEG, START_DEG, Sandbox, fuzz_settings, record
from hypothesis import given
from hypothesis import strategies as st

# ----------------------------------------------------------------------------- family 7: the argument parser


def _number_token() -> st.SearchStrategy[tuple[str, bool]]:
    """(token, is a finite float literal) in many notations."""
    finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e3, max_value=1e3)
    formats = st.sampled_from(["{:.3e}", "{:.6g}", "{:.17g}", "{:e}", "{:.2f}", "{:.1E}"])
    literal = st.tuples(finite, formats).map(lambda t: (t[1].format(t[0]), True))
    odd = st.sampled_from(
        [
            ("-1e-3", True),
            ("-1.4e-1", True),
            ("-.5", True),
            ("-5.", True),
            ("1_000", True),
            ("+3", True),
            ("-0", True),
            ("nan", False),
            ("-nan", False),
            ("inf", False),
            ("-inf", False),
            ("Infinity", False),
            ("1e999", False),
            ("-1e999", False),
            ("0x10", False),
            ("", False),
            ("--", False),
            ("-x", False),
            ("1,5", False),
            ("1e", False),
            (" 2 ", True),
            ("٣", True),
        ]
    )
    return st.one_of(literal, odd)


COMMANDS_6 = {"ik": [], "fk": []}


@fuzz_settings(500)
@given(
    command=st.sampled_from(["ik", "fk", "line", "check", "plan", "map", "simulate", "report", "demo"]),
    tokens=st.lists(_number_token(), min_size=0, max_size=8),
    extra=st.lists(
        st.sampled_from(["--all", "--bogus", "-h", "--period", "--payload", "--out", "--via", "-1"]),
        max_size=2,
    ),
)
def test_family7_argument_parser(
    sandbox: Sandbox, command: str, tokens: list[tuple[str, bool]], extra: list[str]
) -> None:
    """Numbers in any notation are numbers: a command's numeric arguments, given
    six well-formed values, parse to exactly float(token); anything else is a
    one-line usage error (exit 2), never a TypeError."""
    words = [t for t, _ in tokens]
    if command in ("ik", "fk"):
        argv = [command, *words, *extra]
    elif command == "line":
        argv = [command, "--start", *words, "--end", *map(str, END_DEG), *extra]
    elif command == "check":
        argv = [command, "t.csv", "--start", *words, "--end", *map(str, END_DEG), *extra]
    elif command == "simulate":
        argv = [command, "s.toml", "--noise", *words[:2], "--pick-time", *words[2:3], *extra]
    elif command == "demo":
        argv = [command, "--pose", *words, *extra]
    else:
        argv = [command, "s.toml", "--out", *words[:1], *extra]
    rep = sandbox.run({"op": "parse", "argv": argv}, 30)
    six_numbers = len(tokens) == 6 and all(ok for _, ok in tokens) and not extra
    expect = "ok" if six_numbers and command in ("ik", "fk", "line", "check", "demo") else "any"
    if expect == "ok" and rep["outcome"] == "ok":
        key = {"ik": "pose", "fk": "q", "line": "start", "check": "start", "demo": "pose"}[command]
        got = rep["values"][key]
        want = [float(t) for t in words]
        if got != want:
            rep = {**rep, "outcome": "ok", "detail": f"parsed {got}, expected {want}"}
            expect = "error"  # a silently different number is a wrong success
    record("7 argument parser", f"{argv}", rep, expect)


@fuzz_settings(60)
@given(tokens=st.lists(_number_token(), min_size=6, max_size=6), command=st.sampled_from(["ik", "fk"]))
def test_family7_ik_fk_run(sandbox: Sandbox, tokens: list[tuple[str, bool]], command: str) -> None:
    """ik and fk run end to end on hostile numbers: an answer or one clean line."""
    argv = [command, *[t for t, _ in tokens]]
    rep = sandbox.run({"op": "cli", "argv": argv}, 30)
    record("7 argument parser", f"{argv} (run)", rep)


# ----------------------------------------------------------------------------- family 10: bad values silently accepted

option_values = st.one_of(
    st.sampled_from(
        [
            "nan",
            "-nan",
            "inf",
            "-inf",
            "-5",
            "0",
            "-0",
            "-1e-3",
            "1e-3",
            "1e300",
            "3601",
            "1001",
            "2.5",
            "0.01",
            "1e-5",
            "0.5",
        ]
    ),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
)


def _valid_option(option: str, text: str) -> bool:
    try:
        x = float(text)
    except ValueError:
        return False
    if not math.isfinite(x):
        return False
    return {
        "--payload": 0 <= x <= 1000,
        "--period": 0 < x <= 1,
        "--pick-time": 0 <= x <= 3600,
        "--noise": 0 <= x <= 1,
    }[option]


@fuzz_settings(250)
@given(
    command=st.sampled_from(["line", "check", "simulate"]),
    option=st.sampled_from(["--payload", "--period", "--pick-time", "--noise"]),
    value=option_values,
)
def test_family10_bad_values_refused(
    sandbox: Sandbox, trajectory_files: dict[str, bytes], command: str, option: str, value: str
) -> None:
    """Every numeric option refuses NaN, infinity and values out of its range at
    parse time (one line, exit 2), and reads valid ones as exactly float(text)."""
    if command != "simulate" and option in ("--pick-time", "--noise"):
        option = "--payload"
    if command in ("line", "simulate") and option == "--period":
        option = {"line": "--payload", "simulate": "--pick-time"}[command]
    base = {
        "line": ["line", "--start", *map(str, START_DEG), "--end", *map(str, SHORT_END_DEG)],
        "check": ["check", "t.csv"],
        "simulate": ["simulate", "s.toml", "--controller", "pd", "--no-plots", "--out", "o"],
    }[command]
    vals = [value, "0"] if option == "--noise" else [value]
    argv = [*base, option, *vals]
    valid = _valid_option(option, value)
    rep = sandbox.run({"op": "parse", "argv": argv}, 30)
    if valid and rep["outcome"] == "ok":
        key = option.lstrip("-").replace("-", "_")
        got = rep["values"][key]
        got = got[0] if isinstance(got, list) else got
        if got != float(value):
            rep = {**rep, "detail": f"{option} {value!r} parsed as {got}"}
            valid = False
    record("10 bad values accepted", f"{argv}", rep, "ok" if valid else "error")


@fuzz_settings(40)
@given(scale=st.sampled_from([1e100, 1e150, 1e200, 1e300, 1e308]), joint=st.integers(0, 5))
def test_family10_inverse_dynamics_never_returns_nan(sandbox: Sandbox, scale: float, joint: int) -> None:
    qd = np.zeros(6)
    qd[joint] = scale
    rep = sandbox.run({"op": "api", "target": "inverse_dynamics", "args": (np.zeros(6), qd, np.zeros(6))}, 30)
    record("10 bad values accepted", f"inverse_dynamics qd[{joint}] = {scale}", rep)

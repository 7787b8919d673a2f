"""The fuzz harness: families 1-3 (extreme limits, valid input that never finishes, robot names that become paths). The harness and how it judges a case:
:mod:`fuzz_blocks`.
"""

from __future__ import annotations

import json
import string

import numpy as np
from fuzz_blocks import END, END_DEG, START
from fuzz_harness import START_DEG, Sandbox, cheap_scenario, fuzz_settings, record
from hypothesis import given
from hypothesis import strategies as st

# ----------------------------------------------------------------------------- family 1: small or huge limits


limit_values = st.sampled_from([1e-300, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 1e-2, 1e3, 1e9, 1e100, 1e300, 1.7e308])


@fuzz_settings(40, shrink=False)
@given(kind=st.sampled_from(["velocity", "acceleration", "jerk"]), value=limit_values, via_cli=st.booleans())
def test_family1_extreme_limits(sandbox: Sandbox, kind: str, value: float, via_cli: bool) -> None:
    lim = {"velocity": [1.0] * 6, "acceleration": [1.0] * 6, "jerk": [10.0] * 6}
    lim[kind] = [value] * 6
    case = f"limits {kind} = [{value}]*6 ({'CLI' if via_cli else 'API'})"
    if via_cli:
        toml = 'units = "rad"\ntorque = false\n' + "".join(f"{k} = {json.dumps(v)}\n" for k, v in lim.items())
        argv = [
            "line",
            "--start",
            *map(str, START_DEG),
            "--end",
            *map(str, END_DEG),
            "--limits",
            "l.toml",
            "--out",
            "o.csv",
        ]
        rep = sandbox.run(
            {"op": "cli", "argv": argv, "files": {"work/cwd/l.toml": toml.encode()}, "outputs": ["o.csv"]}, 30
        )
    else:
        import armduet

        limits = armduet.Limits(
            np.array(lim["velocity"]), np.array(lim["acceleration"]), np.array(lim["jerk"])
        )
        rep = sandbox.run(
            {"op": "api", "target": "plan_line", "args": (START, END), "kwargs": {"limits": limits}}, 30
        )
    record("1 small/huge limits", case, rep)


# ----------------------------------------------------------------------------- family 2: valid input that never finishes


@fuzz_settings(15, shrink=False)
@given(
    hand=st.sampled_from([None, 0.5, 0.05, 0.01, 1e-3]),
    hand_w=st.sampled_from([None, 1.0, 0.1]),
    period=st.sampled_from([0.01, 1e-3, 2e-4, 1e-4]),
)
def test_family2_slow_valid_input(
    sandbox: Sandbox, hand: float | None, hand_w: float | None, period: float
) -> None:
    import armduet

    lim = armduet.Limits.table_6_2()
    limits = armduet.Limits(
        lim.velocity, lim.acceleration, lim.jerk, hand_speed=hand, hand_angular_speed=hand_w
    )
    rep = sandbox.run(
        {
            "op": "api",
            "target": "plan_line",
            "args": (START, END),
            "kwargs": {"limits": limits, "period": period},
        },
        20,  # the issue saw no answer in 40 s; the line plans in 0.2 s without the hand limits
    )
    record(
        "2 never finishes",
        f"hand_speed {hand} m/s, hand_angular_speed {hand_w} rad/s, period {period} s",
        rep,
    )


# ----------------------------------------------------------------------------- family 3: robot names become paths

name_text = st.one_of(
    st.sampled_from(
        [
            "../escaped",
            "/abs/dir/x",
            "{CASE}/abs/x",
            "left/arm",
            "a" * 300,
            "a\x00b",
            "arm_move1",
            "ROBOT1",
            "robot1",
            ".",
            "..",
            "",
            "con",
            "nul.txt",
            "a.",
            "-a",
            "a b",
            "é",
            "r\n",
            "x" * 64,
            "x" * 65,
        ]
    ),
    st.text(alphabet=string.ascii_letters + string.digits + '_-./\\ \x00:*?"<>|é', min_size=0, max_size=70),
)


def _contained(name: str) -> str:
    """A hostile name that, if an unfixed armduet wrote it as a path, still lands in the
    sandbox: absolute names start at the case folder, and at most two '..' climb."""
    if name.startswith(("/", "\\")):
        name = "{CASE}" + name
    while name.count("..") > 2:
        name = name.replace("..", ".", 1)
    return name


@fuzz_settings(150)
@given(name1=name_text, name2=name_text, cli=st.integers(0, 9))
def test_family3_robot_names(sandbox: Sandbox, name1: str, name2: str, cli: int) -> None:
    """Names as a scenario gives them: an unsafe one is refused at load; a safe one
    writes only NAME.csv (+ .json) inside --out. One case in ten runs ``armduet plan``."""
    text = cheap_scenario(_contained(name1), _contained(name2))
    files = {"work/cwd/s.toml": text.encode("utf-8", "surrogatepass")}
    if cli == 0:
        rep = sandbox.run(
            {
                "op": "cli",
                "argv": ["plan", "s.toml", "--out", "o", "--no-plots"],
                "files": files,
                "outputs": ["o"],
            },
            60,
        )
    else:
        rep = sandbox.run({"op": "api", "target": "load_scenario", "args": ("s.toml",), "files": files}, 30)
    record("3 robot names", f"names {name1!r}, {name2!r} ({'plan' if cli == 0 else 'load'})", rep)

"""The fuzz harness: family 11 (untyped Python errors). The harness and how it judges a case:
:mod:`fuzz_blocks`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from fuzz_blocks import END, SHORT_END, START, any_float, junk, vec
from fuzz_harness import Sandbox, fuzz_settings, record
from hypothesis import given
from hypothesis import strategies as st

# ----------------------------------------------------------------------------- family 11: untyped Python errors

pose6 = vec(6, START)


@st.composite
def api_case(draw: Any) -> tuple[str, tuple[Any, ...], dict[str, Any], dict[str, bytes], str]:
    """(target, args, kwargs, files, expect): a public function with one or more spoiled arguments."""
    target = draw(
        st.sampled_from(
            [
                "pose_from_euler",
                "pose_from_euler_deg",
                "euler_deg",
                "Limits",
                "Limits.from_mapping",
                "Limits.from_file",
                "plan_line",
                "plan_path",
                "check",
                "read_csv",
                "load_scenario",
                "scenario_from_mapping",
                "tuning",
            ]
        )
    )
    files: dict[str, bytes] = {}
    if target in ("pose_from_euler", "pose_from_euler_deg"):
        return target, (draw(vec(3)), draw(vec(3))), {}, files, "any"
    if target == "euler_deg":
        return (
            target,
            (
                draw(
                    st.one_of(
                        junk,
                        st.sampled_from([np.eye(4), np.eye(3), np.zeros((4, 4)), np.full((3, 3), np.nan)]),
                    )
                ),
            ),
            {},
            files,
            "any",
        )
    if target == "Limits":
        args = tuple(draw(st.one_of(vec(6, [1.0] * 6), st.just(np.ones(6)))) for _ in range(3))
        kw = draw(
            st.fixed_dictionaries(
                {},
                optional={
                    "torque": junk,
                    "hand_speed": st.one_of(junk, any_float),
                    "hand_angular_speed": any_float,
                },
            )
        )
        return target, args, kw, files, "any"
    if target == "Limits.from_mapping":
        doc = {
            "units": "rad",
            "velocity": [1.0] * 6,
            "acceleration": [1.0] * 6,
            "jerk": [1.0] * 6,
            "torque": False,
        }
        key = draw(st.sampled_from([*doc, "hand_speed", "hand_angular_speed", "extra", None]))
        bad = draw(junk)
        if key is None:
            return target, (bad,), {}, files, "any"
        return target, ({**doc, key: bad},), {}, files, "any"
    if target in ("Limits.from_file", "read_csv", "load_scenario"):
        content = draw(
            st.one_of(
                st.binary(max_size=200),
                st.text(max_size=200).map(lambda t: t.encode("utf-8", "surrogatepass")),
            )
        )
        path = draw(st.one_of(st.just("f.txt"), junk))
        files["work/cwd/f.txt"] = content
        return target, (path,), {}, files, "any"
    if target == "scenario_from_mapping":
        return target, (draw(junk),), {}, files, "any"
    if target == "tuning":
        key = draw(
            st.sampled_from(
                [
                    "rho1_fw",
                    "rho2_fw",
                    "delta1",
                    "kd",
                    "max_bisections",
                    "strict_estimate",
                    "max_periods",
                    "bogus",
                ]
            )
        )
        value = draw(st.one_of(junk, st.sampled_from([10**12, 2**64, -1, 0, 1.5, 65, True])))
        return "plan_line", (START, SHORT_END), {"tuning": {key: value}}, files, "any"
    spoil = draw(
        st.sampled_from(
            [
                "start",
                "end",
                "period",
                "limits",
                "method",
                "payload",
                "orientation",
                "relaxation",
                "flags",
                "q_start",
            ]
        )
    )
    kw: dict[str, Any] = {}
    start, end = START, SHORT_END
    value = draw(junk)
    if spoil == "start":
        start = draw(pose6)
    elif spoil == "end":
        end = draw(pose6)
    else:
        kw[spoil] = value
    if target == "plan_line":
        return target, (start, end), kw, files, "any"
    if target == "plan_path":
        poses = draw(
            st.one_of(st.just([]), st.just([start]), st.just([start, end]), junk, st.lists(pose6, max_size=3))
        )
        return target, (poses,), kw, files, "any"
    # check
    q = draw(
        st.one_of(
            junk,
            st.sampled_from(
                [
                    np.zeros((0, 6)),
                    np.zeros((3, 5)),
                    np.full((4, 6), np.nan),
                    np.full((4, 6), 1e300),
                    np.zeros((1, 6)),
                ]
            ),
        )
    )
    ckw = draw(
        st.fixed_dictionaries(
            {"period": st.one_of(st.just(0.01), any_float, junk)},
            optional={
                "waypoints": st.one_of(junk, st.just([START, END])),
                "off_path": junk,
                "rest_after": junk,
                "orientation": junk,
            },
        )
    )
    return "check", (q,), ckw, files, "any"


@fuzz_settings(500)
@given(case=api_case())
def test_family11_python_api_errors_are_typed(sandbox: Sandbox, case: tuple[Any, ...]) -> None:
    target, args, kwargs, files, expect = case
    if target == "plan_path" and isinstance(args[0], list) and len(args[0]) < 2:
        expect = "error"
    rep = sandbox.run({"op": "api", "target": target, "args": args, "kwargs": kwargs, "files": files}, 30)
    record("11 untyped Python errors", f"{target}{args!r:.150} {kwargs!r:.150}", rep, expect)

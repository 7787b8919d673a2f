"""The fuzz harness: families 6 and 8 (scenario entries of the wrong kind, unknown names and huge values). The harness and how it judges a case:
:mod:`fuzz_blocks`.
"""

from __future__ import annotations

import json
import math
from typing import Any

from fuzz_blocks import cheap_mapping, junk
from fuzz_harness import Sandbox, cheap_scenario, fuzz_settings, record
from hypothesis import given
from hypothesis import strategies as st

# ----------------------------------------------------------------------------- family 6: scenario entries of the wrong kind


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


def _replace(doc: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    doc = json.loads(json.dumps(doc))
    node = doc
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    return doc


CHEAP_PATHS = None


@fuzz_settings(400)
@given(which=st.integers(0, 10**6), value=junk, extra_key=st.booleans())
def test_family6_scenario_entries_of_the_wrong_kind(
    sandbox: Sandbox, which: int, value: Any, extra_key: bool
) -> None:
    doc = cheap_mapping()
    paths = _paths(doc)
    path = paths[which % len(paths)]
    bad = _replace(doc, path, value)
    if extra_key and isinstance(bad, dict):
        bad["robot"] = [1, 2] if which % 3 == 0 else bad.get("robot")
    rep = sandbox.run({"op": "api", "target": "scenario_from_mapping", "args": (bad,)}, 30)
    record("6 scenario entry kinds", f"{'/'.join(map(str, path))} = {value!r:.80}", rep)


# ----------------------------------------------------------------------------- family 8: unknown names and huge values

numeric_leaf_values = st.sampled_from(
    [1e6, 1e9, 1e300, -1e300, 1e-300, 3601.0, 1e5, 100.0, 10.5, 1000.5, 2**63]
)


@fuzz_settings(150)
@given(
    what=st.sampled_from(["names", "huge"]),
    moving=st.one_of(st.none(), st.sampled_from(["robot1", "robot2", "nobody", "", "ROBOT1", "robot1 "])),
    other=st.one_of(st.none(), st.sampled_from(["robot1", "robot2", "nobody", ""])),
    command=st.sampled_from(["map", "report"]),
    which=st.integers(0, 10**6),
    value=numeric_leaf_values,
    run_plan=st.integers(0, 4),
)
def test_family8_unknown_names_and_huge_values(
    sandbox: Sandbox,
    what: str,
    moving: str | None,
    other: str | None,
    command: str,
    which: int,
    value: float,
    run_plan: int,
) -> None:
    if what == "names":
        names = ("robot1", "robot2")
        mv = moving or names[0]
        ot = other or next(n for n in names if n != mv)
        valid = moving in (None, *names) and other in (None, *names) and mv != ot
        argv = [command, "s.toml", "--out", "o"]
        argv += ["--moving", moving] if moving is not None else []
        argv += ["--other", other] if other is not None else []
        # A valid pair is only parsed: its map or report takes seconds to minutes and
        # holds nothing hostile. A bad name must be refused before any planning, so
        # those run in full.
        rep = sandbox.run(
            {
                "op": "parse" if valid else "cli",
                "argv": argv,
                "files": {"work/cwd/s.toml": cheap_scenario().encode()},
                "outputs": ["o"],
            },
            90,
        )
        record("8 unknown names, huge values", f"{argv}", rep, "any" if valid else "error")
        return
    doc = cheap_mapping()
    doc["resolve"] = {"clearance": 0.001, "detour_allowance": 0.02}
    doc["robot"][0]["move"][0]["start_time"] = 0.0
    doc["robot"][0]["max_start_delay"] = 0.5
    doc["robot"][0]["deadline"] = 3.0
    leaves = [
        p
        for p in _paths(doc)
        if isinstance(_get(doc, p), (int, float)) and not isinstance(_get(doc, p), bool)
    ]
    path = leaves[which % len(leaves)]
    bad = _replace(doc, path, value)
    if run_plan == 0:
        import tomllib  # noqa: F401  (the scenario is written as TOML for the command line)

        text = _toml(bad)
        rep = sandbox.run(
            {
                "op": "cli",
                "argv": ["plan", "s.toml", "--out", "o", "--no-plots"],
                "files": {"work/cwd/s.toml": text.encode()},
                "outputs": ["o"],
            },
            90,
        )
    else:
        rep = sandbox.run({"op": "api", "target": "scenario_from_mapping", "args": (bad,)}, 30)
    record("8 unknown names, huge values", f"{'/'.join(map(str, path))} = {value!r}", rep)


def _get(doc: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        doc = doc[p]
    return doc


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("nan" if math.isnan(v) else ("inf" if v > 0 else "-inf"))
    if isinstance(v, (int, str)):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(v)


def _toml(doc: dict[str, Any]) -> str:
    """A scenario mapping as TOML (tables inline, robots as arrays of tables)."""
    out = []
    for key, value in doc.items():
        if key == "robot":
            for r in value:
                out.append("[[robot]]")
                for k, v in r.items():
                    if k != "move":
                        out.append(f"{k} = {_toml_value(v)}")
                for m in r.get("move", []):
                    out.append("[[robot.move]]")
                    out += [f"{k} = {_toml_value(v)}" for k, v in m.items()]
        else:
            out.append(f"[{key}]")
            out += [f"{k} = {_toml_value(v)}" for k, v in value.items()]
    return "\n".join(out) + "\n"

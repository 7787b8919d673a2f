"""The fuzz harness: families 4-5 (OS and encoding errors, the verifier on damaged files). The harness and how it judges a case:
:mod:`fuzz_blocks`.
"""

from __future__ import annotations

import json
from typing import Any

from fuzz_harness import SHORT_END_DEG, START_DEG, Sandbox, cheap_scenario, fuzz_settings, record
from hypothesis import given
from hypothesis import strategies as st

# ----------------------------------------------------------------------------- family 4: OS and encoding errors

PATH_KINDS = [
    "missing",
    "folder",
    "file_as_folder",
    "binary",
    "latin1",
    "empty",
    "bom",
    "fifo",
    "nul_name",
    "good",
]


def _input_file(kind: str, good: bytes, name: str) -> tuple[str, dict[str, bytes], list[str], list[str]]:
    """(path argument, files, folders, fifos) for an input file of ``kind``."""
    files: dict[str, bytes] = {"work/cwd/plain": b"x"}
    if kind == "missing":
        return "nope/" + name, files, [], []
    if kind == "folder":
        return "adir", files, ["work/cwd/adir"], []
    if kind == "file_as_folder":
        return "plain/" + name, files, [], []
    if kind == "binary":
        files[f"work/cwd/{name}"] = b"\x00\x01\x02" + good
    elif kind == "latin1":
        files[f"work/cwd/{name}"] = good + "# caf\xe9\n".encode("latin-1")
    elif kind == "empty":
        files[f"work/cwd/{name}"] = b""
    elif kind == "bom":
        files[f"work/cwd/{name}"] = b"\xef\xbb\xbf" + good
    elif kind == "fifo":
        return name, files, [], [f"work/cwd/{name}"]
    elif kind == "nul_name":
        return "a\x00b", files, [], []
    else:
        files[f"work/cwd/{name}"] = good
    return name, files, [], []


OUT_KINDS = ["new", "existing_folder", "existing_file", "under_file", "deep_new", "empty_name", "dot"]


def _output_path(kind: str, is_folder: bool) -> tuple[str, dict[str, bytes], list[str]]:
    files = {"work/cwd/plain": b"x"}
    name = "outdir" if is_folder else "out.json"
    if kind == "existing_folder":
        return (name if is_folder else "adir"), files, ["work/cwd/" + (name if is_folder else "adir")]
    if kind == "existing_file":
        files[f"work/cwd/{name}"] = b"previous contents\n"
        return name, files, []
    if kind == "under_file":
        return "plain/" + name, files, []
    if kind == "deep_new":
        return "a/b/c/" + name, files, []
    if kind == "empty_name":
        return "", files, []
    if kind == "dot":
        return ".", files, []
    return name, files, []


LIMITS_TOML = b'units = "deg"\nvelocity = [100, 95, 100, 150, 130, 110]\nacceleration = [45, 40, 75, 70, 90, 80]\njerk = [700, 500, 2100, 4000, 2100, 8100]\ntorque = false\n'


@fuzz_settings(300)
@given(
    which=st.sampled_from(
        ["check", "limits", "scenario", "out_csv", "summary", "plot", "plan_out", "map_out"]
    ),
    in_kind=st.sampled_from(PATH_KINDS),
    out_kind=st.sampled_from(OUT_KINDS),
)
def test_family4_os_and_encoding(
    sandbox: Sandbox, trajectory_files: dict[str, bytes], which: str, in_kind: str, out_kind: str
) -> None:
    line = ["line", "--start", *map(str, START_DEG), "--end", *map(str, SHORT_END_DEG)]
    fifos: list[str] = []
    outputs: list[str] = []
    if which in ("check", "limits", "scenario"):
        good = {
            "check": trajectory_files["csv"],
            "limits": LIMITS_TOML,
            "scenario": cheap_scenario().encode(),
        }[which]
        name = {"check": "t.csv", "limits": "l.toml", "scenario": "s.toml"}[which]
        path, files, dirs, fifos = _input_file(in_kind, good, name)
        if which == "check":
            argv = ["check", path]
        elif which == "limits":
            argv = [*line, "--limits", path]
        else:
            argv = ["plan", path, "--out", "o", "--no-plots"]
            outputs = ["o"]
        case = f"{which} input {in_kind}: {argv}"
    else:
        if which in ("plot", "map_out") and out_kind not in ("existing_file", "under_file", "empty_name"):
            # figures take seconds to draw: only the refused kinds of these folders run in full
            which = {"plot": "summary", "map_out": "plan_out"}[which]
        is_folder = which in ("plot", "plan_out", "map_out")
        path, files, dirs = _output_path(out_kind, is_folder)
        files["work/cwd/s.toml"] = cheap_scenario().encode()
        if which == "out_csv":
            path = path.replace("out.json", "out.csv")
            argv = [*line, "--out", path]
        elif which == "summary":
            argv = [*line, "--summary", path]
        elif which == "plot":
            argv = [*line, "--plot", path]
        elif which == "plan_out":
            argv = ["plan", "s.toml", "--out", path, "--no-plots"]
        else:
            argv = ["map", "s.toml", "--out", path]
        outputs = [path] if path not in ("", ".") else ["."]
        case = f"{which} output {out_kind}: {argv}"
        if out_kind in ("existing_file",) and is_folder:
            # a file where a folder goes: must be refused, and the file left as it was
            outputs = []
    rep = sandbox.run(
        {"op": "cli", "argv": argv, "files": files, "dirs": dirs, "fifos": fifos, "outputs": outputs}, 60
    )
    expect = (
        "error" if (in_kind not in ("good", "bom") and which in ("check", "limits", "scenario")) else "any"
    )
    record("4 OS and encoding", case, rep, expect)


# ----------------------------------------------------------------------------- family 5: the verifier on damaged files


def _damage_csv(data: bytes, how: str, at: float, junk_text: str) -> bytes:
    lines = data.split(b"\n")
    i = 1 + int(at * (len(lines) - 2))
    if how == "truncate":
        return data[: int(at * len(data))]
    if how == "short_row":
        lines[i] = b",".join(lines[i].split(b",")[: max(1, int(at * 50))])
    elif how == "long_row":
        lines[i] = lines[i] + b",1,2"
    elif how == "bad_cell":
        cells = lines[i].split(b",")
        cells[min(len(cells) - 1, 26 + int(at * 6))] = junk_text.encode("utf-8", "replace")
        lines[i] = b",".join(cells)
    elif how == "nan_cell":
        cells = lines[i].split(b",")
        cells[26] = b"nan"
        lines[i] = b",".join(cells)
    elif how == "drop_header_column":
        lines[0] = lines[0].replace(b",q3,", b",qq,")
    elif how == "duplicate_header":
        lines[0] = lines[0].replace(b",q3,", b",q2,")
    elif how == "no_rows":
        lines = lines[:1]
    elif how == "nul":
        lines[i] = lines[i][:5] + b"\x00" + lines[i][5:]
    elif how == "quote":
        lines[i] = b'"' + lines[i]
    elif how == "huge_value":
        cells = lines[i].split(b",")
        cells[26] = b"1e308"
        lines[i] = b",".join(cells)
    return b"\n".join(lines)


sidecar_json = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-5, 5), st.floats(allow_nan=False), st.text(max_size=8)),
    lambda inner: st.one_of(
        st.lists(inner, max_size=6), st.dictionaries(st.text(max_size=10), inner, max_size=5)
    ),
    max_leaves=15,
)


def _damage_sidecar(data: bytes, how: str, key: str, value: Any, at: float) -> bytes:
    if how == "truncate":
        return data[: int(at * len(data))]
    if how == "bytes":
        return data[:10] + b"\xff\xfe" + data[10:]
    doc = json.loads(data)
    if how == "replace_key":
        doc["inputs"][key] = value
    elif how == "drop_key":
        doc["inputs"].pop(key, None)
    elif how == "replace_inputs":
        doc["inputs"] = value
    elif how == "whole":
        doc = value
    elif how == "nan_text":
        return json.dumps(doc).replace('"period_s": 0.01', '"period_s": NaN').encode()
    return json.dumps(doc).encode()


@fuzz_settings(300)
@given(
    target=st.sampled_from(["csv", "sidecar", "both"]),
    csv_how=st.sampled_from(
        [
            "truncate",
            "short_row",
            "long_row",
            "bad_cell",
            "nan_cell",
            "drop_header_column",
            "duplicate_header",
            "no_rows",
            "nul",
            "quote",
            "huge_value",
        ]
    ),
    side_how=st.sampled_from(
        ["truncate", "bytes", "replace_key", "drop_key", "replace_inputs", "whole", "nan_text"]
    ),
    key=st.sampled_from(["waypoints", "period_s", "limits", "orientation", "rest_after", "payload", "robot"]),
    value=sidecar_json,
    at=st.floats(0, 1),
    junk_text=st.text(max_size=12),
    options=st.lists(
        st.sampled_from(
            [
                ["--period", "0"],
                ["--period", "-1e-3"],
                ["--payload", "nan"],
                ["--torque"],
                ["--period", "0.01"],
                ["--start", *map(str, START_DEG)],
            ]
        ),
        max_size=2,
    ),
)
def test_family5_check_damaged_files(
    sandbox: Sandbox,
    trajectory_files: dict[str, bytes],
    target: str,
    csv_how: str,
    side_how: str,
    key: str,
    value: Any,
    at: float,
    junk_text: str,
    options: list[list[str]],
) -> None:
    csv_bytes, side_bytes = trajectory_files["csv"], trajectory_files["json"]
    if target in ("csv", "both"):
        csv_bytes = _damage_csv(csv_bytes, csv_how, at, junk_text)
    if target in ("sidecar", "both"):
        side_bytes = _damage_sidecar(side_bytes, side_how, key, value, at)
    argv = ["check", "t.csv", *[a for o in options for a in o]]
    rep = sandbox.run(
        {
            "op": "cli",
            "argv": argv,
            "files": {"work/cwd/t.csv": csv_bytes, "work/cwd/t.csv.json": side_bytes},
        },
        60,
    )
    record(
        "5 damaged check files",
        f"{target}: csv {csv_how}, sidecar {side_how} {key}={value!r:.60}; {argv}",
        rep,
    )

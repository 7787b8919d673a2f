"""Regression tests of the hostile-input families 4-5 (OS and encoding errors, the verifier on damaged files), one per family, with the
family's own examples. How commands are run and what every refused case is
checked for: :mod:`hostile_blocks`.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hostile_blocks import END, SHORT_END, START, refused, tree

import armduet
from armduet import cli

# ----------------------------------------------------------------------------- 4. OS and encoding errors


@pytest.mark.parametrize(
    "argv, words",
    [
        (["check", "missing.csv"], ["InputFileError", "missing.csv", "no such"]),
        (["check", "adir"], ["InputFileError", "adir", "folder"]),
        (
            ["line", "--start", *START, "--end", *END, "--limits", "missing.toml"],
            ["LimitsError", "missing.toml"],
        ),
        (["line", "--start", *START, "--end", *END, "--limits", "adir"], ["LimitsError", "folder"]),
        (["plan", "adir"], ["ScenarioError", "adir", "folder"]),
        (["plan", "plain/x.toml"], ["ScenarioError", "plain/x.toml"]),
        (["plan", "two_pumas_table", "--out", "plain"], ["OutputError", "plain"]),
        (
            ["line", "--start", *START, "--end", *SHORT_END, "--out", "adir"],
            ["OutputError", "adir", "folder"],
        ),
        (["line", "--start", *START, "--end", *SHORT_END, "--out", "plain/x.csv"], ["OutputError", "plain"]),
        (["line", "--start", *START, "--end", *SHORT_END, "--summary", "adir"], ["OutputError", "adir"]),
        (["line", "--start", *START, "--end", *SHORT_END, "--plot", "plain"], ["OutputError", "plain"]),
        (["check", "latin1.csv"], ["InputFileError", "latin1.csv", "line 2", "UTF-8"]),
        (["line", "--start", *START, "--end", *END, "--limits", "latin1.toml"], ["LimitsError", "UTF-8"]),
        (["plan", "latin1.toml"], ["ScenarioError", "latin1.toml", "UTF-8"]),
        (["check", "good.csv"], ["InputFileError", "good.csv.json", "UTF-8"]),
    ],
)
def test_family4_os_and_encoding_errors(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    argv: list[str],
    words: list[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "adir").mkdir()
    (tmp_path / "plain").write_text("a file")
    (tmp_path / "latin1.csv").write_bytes(b"t,q1,q2,q3,q4,q5,q6\n0,1,2,3,4,5,6 caf\xe9\n")
    (tmp_path / "latin1.toml").write_bytes(b"# caf\xe9\n")
    (tmp_path / "good.csv").write_text("t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n")
    (tmp_path / "good.csv.json").write_bytes(b'{"inputs": {"robot": "caf\xe9"}}')
    before = tree(tmp_path)
    refused(capsys, argv, *words)
    assert tree(tmp_path) == before


def test_family4_an_error_after_some_output_changes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """An output that cannot be written is refused before any work, and a failure in the
    middle of writing (a NaN reaching the writer after the CSV was written) leaves every
    output as it was, with no temporary file (no DIR.tmp) behind."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "o.csv").write_text("previous contents")
    (tmp_path / "plain").write_text("a file")
    before = tree(tmp_path)
    refused(
        capsys,
        ["line", "--start", *START, "--end", *SHORT_END, "--out", "o.csv", "--summary", "plain/s.json"],
        "OutputError",
    )
    assert tree(tmp_path) == before
    # A failure in the middle of writing (a NaN reaching the writer) leaves the old file too.
    traj = armduet.plan_line(
        armduet.Puma560(),
        armduet.THESIS_START,
        armduet.THESIS_START + [0.02, 0, 0, 0, 0, 0],
    )
    from armduet import outputs

    with pytest.raises(armduet.OutputError, match="NaN and infinity"), outputs.transaction() as tx:
        traj.to_csv(tx.file("o.csv"))
        outputs.write_json(tx.file("s.json"), {"value": float("inf")})
    assert tree(tmp_path) == before


# ----------------------------------------------------------------------------- 5. the verifier on damaged files


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory: pytest.TempPathFactory) -> tuple[bytes, bytes]:
    folder = tmp_path_factory.mktemp("t")
    assert cli.main(["line", "--start", *START, "--end", *SHORT_END, "--out", str(folder / "t.csv")]) == 0
    return (folder / "t.csv").read_bytes(), (folder / "t.csv.json").read_bytes()


@pytest.mark.parametrize(
    "damage, words",
    [
        ("truncated", ["InputFileError", "fields", "truncated"]),
        ("short_row", ["InputFileError", "line 5", "fields"]),
        ("sidecar {bad", ["InputFileError", "t.csv.json", "not valid JSON"]),
        ("sidecar {}", ["InputFileError", "t.csv.json", "missing key 'inputs'"]),
        ('period_s = "fast"', ["InputFileError", "period_s", "'fast'"]),
        ("header only", ["InputFileError", "no set points"]),
        ("text cell", ["InputFileError", "line 3, column q2", "not a number"]),
    ],
)
def test_family5_check_reports_what_is_wrong_with_a_file(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    trajectory: tuple[bytes, bytes],
    damage: str,
    words: list[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    data, side = trajectory
    lines = data.split(b"\r\n")
    if damage == "truncated":
        data = data[: len(data) // 2]
    elif damage == "short_row":
        lines[4] = b",".join(lines[4].split(b",")[:10])
        data = b"\r\n".join(lines)
    elif damage == "sidecar {bad":
        side = b"{bad"
    elif damage == "sidecar {}":
        side = b"{}"
    elif damage == 'period_s = "fast"':
        doc = json.loads(side)
        doc["inputs"]["period_s"] = "fast"
        side = json.dumps(doc).encode()
    elif damage == "header only":
        data = lines[0] + b"\r\n"
    elif damage == "text cell":
        cells = lines[2].split(b",")
        cells[23] = b"abc"
        lines[2] = b",".join(cells)
        data = b"\r\n".join(lines)
    (tmp_path / "t.csv").write_bytes(data)
    (tmp_path / "t.csv.json").write_bytes(side)
    refused(capsys, ["check", "t.csv"], *words)

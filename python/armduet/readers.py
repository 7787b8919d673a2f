"""The one boundary for reading files: TOML (scenarios, limits), JSON (the
trajectory sidecar) and CSV (trajectories).

Whatever is wrong with a file, the reader raises an :class:`armduet.Error`
subclass naming the file and, where it applies, the line, the column or the
key: a missing path, a folder or a device given as a file, no permission, a
file larger than the reader's cap, NUL bytes (a binary file), bytes that are
not UTF-8, bad TOML or JSON, a truncated or short CSV row, a cell that is not
a finite number, and JSON or TOML values of the wrong kind.
"""

from __future__ import annotations

import csv
import json
import math
import os
import stat
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from armduet import inputs
from armduet.errors import InputFileError

#: Largest scenario, limits or sidecar file read (bytes): far above any real one.
MAX_CONFIG_BYTES = 16 * 2**20
#: Largest trajectory CSV read (bytes): about three million set points.
MAX_CSV_BYTES = 2 * 2**30


def _where(path: Path | str) -> str:
    return str(path)


def read_bytes(path: str | os.PathLike[str], what: str, error: type[Exception], max_bytes: int) -> bytes:
    """The bytes of the regular file at ``path``, or ``error`` saying why not."""
    if not isinstance(path, (str, os.PathLike)):
        raise error(f"{what} file: a path must be a string, got {path!r}")
    p = Path(path)
    where = _where(p)
    try:
        if str(p) == "" or "\0" in str(p):
            raise error(f"{what} file {where!r}: not a valid path")
        try:
            st = p.stat()
        except FileNotFoundError:
            raise error(f"{where}: no such {what} file") from None
        except NotADirectoryError:
            raise error(
                f"{where}: no such {what} file (a part of the path is a file, not a folder)"
            ) from None
        if stat.S_ISDIR(st.st_mode):
            raise error(f"{where}: is a folder, not a {what} file")
        if not stat.S_ISREG(st.st_mode):
            raise error(f"{where}: is not a regular file (a device, pipe or socket), not a {what} file")
        if st.st_size > max_bytes:
            raise error(
                f"{where}: {st.st_size} bytes, larger than the {max_bytes} bytes a {what} file may have"
            )
        chunks, size = [], 0
        with p.open("rb") as f:
            # In pieces: f.read(max_bytes) would reserve the whole cap up front.
            while size <= max_bytes:
                chunk = f.read(min(2**20, max_bytes + 1 - size))
                if not chunk:
                    break
                chunks.append(chunk)
                size += len(chunk)
        data = b"".join(chunks)
    except PermissionError:
        raise error(f"{where}: permission denied reading the {what} file") from None
    except OSError as err:
        raise error(f"{where}: cannot read the {what} file ({err.strerror or err})") from None
    if len(data) > max_bytes:
        raise error(f"{where}: larger than the {max_bytes} bytes a {what} file may have")
    return data


def _line_of(data: bytes, offset: int) -> int:
    return data.count(b"\n", 0, offset) + 1


def read_text(
    path: str | os.PathLike[str],
    what: str,
    error: type[Exception] = InputFileError,
    max_bytes: int = MAX_CONFIG_BYTES,
) -> str:
    """The UTF-8 text of the file at ``path`` (a leading byte-order mark is dropped)."""
    data = read_bytes(path, what, error, max_bytes)
    nul = data.find(b"\0")
    if nul >= 0:
        raise error(f"{path}: line {_line_of(data, nul)}: a NUL byte; a binary file, not a {what} file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise error(
            f"{path}: line {_line_of(data, err.start)}: byte 0x{data[err.start]:02x} is not UTF-8; "
            f"a {what} file is UTF-8 text"
        ) from None
    return text.removeprefix("\ufeff")


def read_toml(path: str | os.PathLike[str], error: type[Exception], what: str) -> dict[str, Any]:
    """The parsed TOML file at ``path``; anything wrong raises ``error`` naming the file."""
    text = read_text(path, what, error)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise error(f"{path}: not valid TOML: {err}") from None
    except RecursionError:
        raise error(f"{path}: not valid TOML: nested too deeply") from None


def _refuse_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def read_json(path: str | os.PathLike[str], error: type[Exception], what: str) -> Any:
    """The parsed JSON file at ``path`` (``NaN``/``Infinity`` refused); anything wrong raises ``error``."""
    text = read_text(path, what, error)
    try:
        return json.loads(text, parse_constant=_refuse_constant)
    except json.JSONDecodeError as err:
        raise error(f"{path}: line {err.lineno} column {err.colno}: not valid JSON: {err.msg}") from None
    except ValueError as err:
        raise error(f"{path}: not valid JSON: {err}") from None
    except RecursionError:
        raise error(f"{path}: not valid JSON: nested too deeply") from None


def read_csv_rows(
    path: str | os.PathLike[str], what: str, error: type[Exception] = InputFileError
) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """The header and the rows (with their line numbers) of a CSV file. Every row
    must have as many fields as the header: a short or long row (a truncated or
    damaged file) is refused with its line. Empty lines are skipped."""
    text = read_text(path, what, error, MAX_CSV_BYTES)
    reader = csv.reader(text.splitlines())
    try:
        header = next(reader, None)
        if not header:
            raise error(f"{path}: empty; a {what} file starts with a header row")
        if len(set(header)) != len(header):
            dup = sorted({h for h in header if header.count(h) > 1})
            raise error(f"{path}: line 1: column(s) {dup} appear more than once")
        rows: list[tuple[int, list[str]]] = []
        for row in reader:
            if not row:
                continue
            if len(row) != len(header):
                raise error(
                    f"{path}: line {reader.line_num}: {len(row)} fields, the header has {len(header)} "
                    "(a truncated or damaged row)"
                )
            rows.append((reader.line_num, row))
    except csv.Error as err:
        raise error(f"{path}: line {reader.line_num}: not valid CSV: {err}") from None
    return header, rows


def csv_column(
    path: Path | str,
    header: list[str],
    rows: list[tuple[int, list[str]]],
    name: str,
    error: type[Exception] = InputFileError,
) -> np.ndarray:
    """Column ``name`` of :func:`read_csv_rows`'s rows as finite floats."""
    j = header.index(name)
    out = np.empty(len(rows))
    for i, (line, row) in enumerate(rows):
        cell = row[j]
        try:
            x = float(cell)
        except ValueError:
            raise error(f"{path}: line {line}, column {name}: {cell[:40]!r} is not a number") from None
        if not math.isfinite(x):
            raise error(f"{path}: line {line}, column {name}: {cell!r} is not a finite number")
        out[i] = x
    return out


def read_trajectory_csv(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A trajectory CSV (``Trajectory.to_csv``): q (N, 6) rad, t (N,) s, the
    phases, and the validated sidecar inputs (``None`` without a sidecar)."""
    header, rows = read_csv_rows(path, "trajectory CSV")
    missing = [c for c in ("t", *[f"q{i}" for i in range(1, 7)]) if c not in header]
    if missing:
        raise InputFileError(f"{path}: missing column(s) {missing}")
    if not rows:
        raise InputFileError(f"{path}: no set points (a header and no rows)")
    q = np.column_stack([csv_column(path, header, rows, f"q{i}") for i in range(1, 7)])
    t = csv_column(path, header, rows, "t")
    phase = [row[header.index("phase")] for _, row in rows] if "phase" in header else [""] * len(rows)
    sidecar = Path(path).with_name(Path(path).name + ".json")
    inputs_ = read_sidecar(sidecar) if os.path.lexists(sidecar) else None
    return {"q": q, "t": t, "phase": phase, "inputs": inputs_}


def read_sidecar(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The ``inputs`` table of a trajectory's ``.json`` sidecar, every key that
    ``armduet check`` uses checked for its kind (the sidecar is a file people
    may not trust: the checker must say what is wrong with it, not crash)."""
    data = read_json(path, InputFileError, "trajectory sidecar")
    err = InputFileError
    if not isinstance(data, dict):
        raise err(f"{path}: must be a JSON object with an 'inputs' object, got {type(data).__name__}")
    if "inputs" not in data:
        raise err(f"{path}: missing key 'inputs'")
    rec = data["inputs"]
    if not isinstance(rec, dict):
        raise err(f"{path}: 'inputs' must be an object, got {inputs.shown(rec)}")
    where = f"{path}: inputs"
    out: dict[str, Any] = dict(rec)
    if rec.get("waypoints") is not None:
        wp = rec["waypoints"]
        if not isinstance(wp, list) or len(wp) < 2:
            raise err(f"{where}.waypoints: must be a list of at least 2 poses, got {inputs.shown(wp)}")
        out["waypoints"] = np.array(
            [inputs.pose(p, f"{where}.waypoints[{i}]", degrees=False, error=err) for i, p in enumerate(wp)]
        )
    if rec.get("period_s") is not None:
        out["period_s"] = inputs.number(
            rec["period_s"],
            f"{where}.period_s",
            unit="s",
            lo=inputs.MIN_PERIOD_S,
            hi=inputs.MAX_PERIOD_S,
            error=err,
        )
    if "orientation" in rec:
        out["orientation"] = inputs.choice(
            rec["orientation"], f"{where}.orientation", ("euler", "slerp"), err
        )
    if "rest_after" in rec and not isinstance(rec["rest_after"], bool):
        raise err(f"{where}.rest_after: must be true or false, got {inputs.shown(rec['rest_after'])}")
    if rec.get("limits") is not None and not isinstance(rec["limits"], dict):
        raise err(f"{where}.limits: must be an object, got {inputs.shown(rec['limits'])}")
    payload = rec.get("payload")
    if payload is not None:
        if not isinstance(payload, dict):
            raise err(
                f"{where}.payload: must be an object with 'mass' (kg) or null, got {inputs.shown(payload)}"
            )
        out["payload"] = {
            "mass": inputs.number(
                payload.get("mass", 0.0),
                f"{where}.payload.mass",
                unit="kg",
                lo=0,
                hi=inputs.MAX_PAYLOAD_KG,
                error=err,
            )
        }
    return out

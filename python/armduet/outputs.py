"""Writing results: the one writer for JSON and CSV files, and transactions.

- :func:`write_json`, :func:`write_csv` and :func:`write_text` write a file
  atomically: into a temporary file with a name unique to the process (in the
  same folder), renamed over the target only when complete, so concurrent
  writers of one path never corrupt it (the last rename wins) and a crash
  leaves the old file. NaN and infinity are never written: a non-finite value
  raises :class:`OutputError` naming the quantity.
- :func:`transaction` makes a command's outputs one unit: every file is
  written into a private staging folder, and moved into place only when the
  whole command succeeded. On any error (or Ctrl-C, or SIGTERM through the
  CLI) nothing at the output paths changes; a SIGKILL leaves at most a hidden
  ``.armduet-stage-*`` folder, removed by the next run in the same place.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import secrets
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from armduet.errors import OutputError
from armduet.transaction import STAGE_PREFIX, Transaction, describe_oserror, shown, transaction

__all__ = [
    "STAGE_PREFIX",
    "Transaction",
    "check_finite",
    "json_text",
    "shown",
    "to_jsonable",
    "transaction",
    "write_csv",
    "write_json",
    "write_text",
]


def to_jsonable(value: Any) -> Any:
    """numpy arrays and scalars to plain lists and floats."""
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    return value


def _first_nonfinite(value: Any, where: str) -> str | None:
    """The key path of the first NaN or infinite number in ``value``, or None."""
    stack: list[tuple[Any, str]] = [(value, where)]
    while stack:
        v, at = stack.pop()
        if isinstance(v, float):
            if not math.isfinite(v):
                return f"{at} = {v}"
        elif isinstance(v, dict):
            stack.extend((x, f"{at}.{k}" if at else str(k)) for k, x in reversed(list(v.items())))
        elif isinstance(v, list):
            stack.extend((x, f"{at}[{i}]") for i, x in reversed(list(enumerate(v))))
    return None


def _write_bytes(path: Path, data: bytes) -> None:
    """Writes ``data`` to a temporary sibling of ``path`` unique to this process,
    then renames it over ``path``; nothing is left behind on failure."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{shown(path)}: is a folder; a file is written here")
    tmp = path.with_name(f".{path.name[:100]}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
        try:
            os.replace(tmp, path)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
    except OSError as err:
        raise OutputError(f"{shown(path)}: cannot write ({describe_oserror(err)})") from None


def write_text(path: str | Path, text: str) -> Path:
    """Writes UTF-8 ``text`` to ``path`` atomically."""
    _write_bytes(Path(path), text.encode("utf-8"))
    return Path(path)


def json_text(data: Any, where: str = "", indent: int | None = 2) -> str:
    """``data`` as JSON text (numpy values as plain numbers); a NaN or infinite
    number raises :class:`OutputError` naming its key path."""
    plain = to_jsonable(data)
    bad = _first_nonfinite(plain, "")
    if bad is not None:
        raise OutputError(f"{where}: {bad}; NaN and infinity are never written")
    try:
        return json.dumps(plain, indent=indent, allow_nan=False)
    except (TypeError, ValueError) as err:
        raise OutputError(f"{where}: cannot be written as JSON ({err})") from None


def write_json(path: str | Path, data: Any, indent: int | None = 2) -> Path:
    """Writes ``data`` as indented JSON (numpy values as plain numbers; SI units
    as computed), atomically. NaN or infinity anywhere raises :class:`OutputError`
    naming the key, and nothing is written."""
    path = Path(path)
    return write_text(path, json_text(data, shown(path), indent))


def write_csv(path: str | Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    """Writes a CSV file atomically. Float cells are written as given by the
    caller's formatting, but a NaN or infinite float anywhere raises
    :class:`OutputError` naming the row and column, and nothing is written.
    Cells may be str, int or float (floats are written with ``repr``, which
    reads back exactly)."""
    path = Path(path)
    buf = io.StringIO(newline="")
    w = csv.writer(buf, lineterminator="\r\n")
    w.writerow(header)
    for i, row in enumerate(rows):
        cells = []
        for j, x in enumerate(row):
            if isinstance(x, (float, np.floating)):
                if not math.isfinite(x):
                    col = header[j] if j < len(header) else str(j)
                    raise OutputError(
                        f"{shown(path)}: row {i + 1}, column {col} = {float(x)}; NaN and infinity are never written"
                    )
                cells.append(repr(float(x)))
            else:
                cells.append(x)
        w.writerow(cells)
    return write_text(path, buf.getvalue())


def check_finite(where: str, columns: Sequence[str], values: np.ndarray) -> None:
    """Raises :class:`OutputError` naming the first NaN or infinite entry of
    ``values`` (rows x columns) with its row and column name."""
    finite = np.isfinite(values)
    if not finite.all():
        i, j = map(int, np.argwhere(~finite)[0])
        raise OutputError(
            f"{shown(where)}: row {i + 1}, column {columns[j]} = {values[i, j]}; NaN and infinity are never written"
        )

"""Writing results: JSON with numpy values as plain numbers."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np


def to_jsonable(value: Any) -> Any:
    """numpy arrays and scalars to plain lists and floats."""
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    return value


def write_json(path: str | Path, data: Any) -> None:
    """Writes ``data`` as indented JSON (numpy values as plain numbers; SI units as computed)."""
    Path(path).write_text(json.dumps(to_jsonable(data), indent=2))

"""Deprecated name of :mod:`armduet.resolve`, the conflict-resolution stage
(the one word for that stage across the core, the bindings, Python and the
CLI is "resolve"). Old scripts keep working: ``armduet.resolution`` and its
submodules (``armduet.resolution.cell``, ``.check``, ``.files``, ``.model``,
``.result``, ``.whole_arm``) are the modules of :mod:`armduet.resolve`.
Import :mod:`armduet.resolve` instead; this alias will be removed.
"""

from __future__ import annotations

import importlib
import sys
import warnings
from typing import Any

from armduet.resolve import *  # the old public names (resolve, Resolution, ...)
from armduet.resolve import __all__  # noqa: F401

#: The module this name stands for.
stage = importlib.import_module("armduet.resolve")

warnings.warn(
    "armduet.resolution is deprecated; import armduet.resolve (the same module, renamed)",
    DeprecationWarning,
    stacklevel=2,
)

for submodule in ("cell", "check", "files", "model", "result", "whole_arm"):
    sys.modules[f"{__name__}.{submodule}"] = importlib.import_module(f"armduet.resolve.{submodule}")

#: Names renamed when the private helpers became public.
RENAMED = {"_check": "final_check", "_windows_clear": "windows_clear"}


def __getattr__(name: str) -> Any:
    return getattr(stage, RENAMED.get(name, name))

"""Exceptions defined in Python, under :class:`armduet.Error` like the core's."""

from __future__ import annotations

from armduet import _core


class ScenarioError(_core.ParameterError):
    """A scenario file is missing a key, has a wrong value, or describes an impossible cell (names file and key)."""


class LimitsError(_core.ParameterError):
    """A limits file or value is missing, malformed or non-positive (names the key)."""

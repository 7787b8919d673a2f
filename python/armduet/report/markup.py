"""HTML pieces of the report: assets, anchors, paragraphs, table values."""

from __future__ import annotations

import html
import math
import re
from importlib import resources
from typing import Any


def asset(name: str) -> str:
    return (resources.files("armduet.report") / name).read_text(encoding="utf-8")


def slug(text: str) -> str:
    s = re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_")
    return s[:60] or "item"


def flush_figures(inner: list[str], figs: list[str]) -> None:
    """Moves the figures gathered so far into one row of the section."""
    if figs:
        inner.append('<div class="armduet-figures">' + "".join(figs) + "</div>")
        figs.clear()


def paragraphs(text: str) -> str:
    """Plain text to HTML: blank lines separate paragraphs, lines starting
    with "- " make a list, `code` spans; everything else is escaped."""
    out = []
    for block in re.split(r"\n\s*\n", text.strip()):
        lines = [ln.strip() for ln in block.strip().splitlines()]
        if not lines or not lines[0]:
            continue

        def inline(s: str) -> str:
            return re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(s))

        if all(ln.startswith("- ") for ln in lines):
            out.append("<ul>" + "".join(f"<li>{inline(ln[2:])}</li>" for ln in lines) + "</ul>")
        else:
            out.append(f"<p>{inline(' '.join(lines))}</p>")
    return "\n".join(out)


def format_value(value: Any, spec: str | None = None) -> str:
    """A table cell: None as an en dash, booleans as yes/no, floats by
    ``spec`` (a format spec such as ".3f") or 4 significant digits."""
    if value is None:
        return "\u2013"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        text = format(value, spec) if spec else f"{value:.4g}"
        # No "-0.000": a value that rounds to zero prints without a sign.
        return text[1:] if text.startswith("-") and float(text) == 0 else text
    if isinstance(value, int) and spec and not spec.endswith(("d", "s")):
        return format(float(value), spec)
    return str(value)


def difference(ours: Any, theirs: Any) -> float | int | None:
    """ours - theirs when both are numbers (not booleans), else None."""
    numbers = (int, float)
    if isinstance(ours, bool) or isinstance(theirs, bool):
        return None
    if isinstance(ours, int) and isinstance(theirs, int):
        return ours - theirs
    if isinstance(ours, numbers) and isinstance(theirs, numbers):
        d = float(ours) - float(theirs)
        return d if math.isfinite(d) else None
    return None

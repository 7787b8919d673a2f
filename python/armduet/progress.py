"""Progress of long runs on stderr: a counter with rate and time left,
redrawn at most every 0.2 s. Quiet when stderr is not a terminal, when
``quiet=True``, or when the environment variable ARMDUET_QUIET is set to
anything but "" or "0".

    with Progress(len(lines), "lines") as bar:
        for line in lines:
            ...
            bar.update()
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterable, Iterator
from typing import IO, Self, TypeVar

T = TypeVar("T")


def quiet_by_default(stream: IO[str] | None = None) -> bool:
    """True when progress should not be shown on ``stream`` (default stderr)."""
    if os.environ.get("ARMDUET_QUIET", "") not in ("", "0"):
        return True
    s = stream if stream is not None else sys.stderr
    try:
        return not s.isatty()
    except (AttributeError, ValueError):
        return True


class Progress:
    """A progress line: ``label: done/total (pct) message, elapsed s, ~left s``.

    ``total``: number of steps (None when unknown). ``quiet``: None decides
    by :func:`quiet_by_default`. ``interval``: least time (s) between redraws."""

    def __init__(
        self,
        total: int | None,
        label: str,
        *,
        quiet: bool | None = None,
        stream: IO[str] | None = None,
        interval: float = 0.2,
    ) -> None:
        self.total = total
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.quiet = quiet_by_default(self.stream) if quiet is None else quiet
        self.interval = interval
        self.done = 0
        self.start = time.monotonic()
        self._last = -1e9
        self._shown = False
        self.message = ""

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def text(self) -> str:
        """The current line (also when quiet)."""
        elapsed = time.monotonic() - self.start
        if self.total:
            pct = 100.0 * self.done / self.total
            left = elapsed / self.done * (self.total - self.done) if self.done else float("nan")
            tail = f", ~{left:.0f} s left" if self.done and self.done < self.total else ""
            head = f"{self.label}: {self.done}/{self.total} ({pct:.0f}%)"
        else:
            head, tail = f"{self.label}: {self.done}", ""
        msg = f" {self.message}" if self.message else ""
        return f"{head}{msg}, {elapsed:.1f} s{tail}"

    def update(self, n: int = 1, message: str | None = None) -> None:
        """Counts ``n`` more steps done and redraws if due."""
        self.done += n
        if message is not None:
            self.message = message
        if self.quiet:
            return
        now = time.monotonic()
        if now - self._last >= self.interval or (self.total is not None and self.done >= self.total):
            self._last = now
            self.stream.write("\r\x1b[2K" + self.text())
            self.stream.flush()
            self._shown = True

    def close(self) -> None:
        """Ends the line (nothing is written when quiet or nothing was shown)."""
        if self._shown and not self.quiet:
            self.stream.write("\r\x1b[2K" + self.text() + "\n")
            self.stream.flush()
            self._shown = False


def progress(
    items: Iterable[T], label: str, total: int | None = None, *, quiet: bool | None = None
) -> Iterator[T]:
    """Yields ``items`` while showing a :class:`Progress` line on stderr."""
    if total is None and hasattr(items, "__len__"):
        total = len(items)  # type: ignore[arg-type]
    with Progress(total, label, quiet=quiet) as bar:
        for item in items:
            yield item
            bar.update()

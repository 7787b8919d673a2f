"""Shared by the Python benches: the median and best of repeated runs."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def timed(repeats: int, f: Callable[[], object]) -> tuple[float, float]:
    """Median and best seconds per run of f (one warm-up run first)."""
    f()
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs), min(runs)

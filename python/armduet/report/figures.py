"""Figures for the report: matplotlib figures rendered to SVG and PNG, here or
in worker processes (:class:`FigurePool`) while the caller goes on."""

from __future__ import annotations

import importlib
import io
import os
import pickle
from collections.abc import Callable
from typing import Any, Self


def render_figure(fig: Any, tight: bool = True, dpi: int = 110) -> tuple[bytes, bytes]:
    """A matplotlib figure as SVG (text as text) and PNG bytes."""
    import matplotlib

    # Text as <text> elements, not glyph outlines: several times smaller.
    crop = {"bbox_inches": "tight"} if tight else {}
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "armduet"}):
        buf = io.BytesIO()
        fig.savefig(buf, format="svg", **crop)
        svg = buf.getvalue()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, **crop)
    return svg, buf.getvalue()


def _render_pickled(data: bytes, tight: bool, dpi: int) -> tuple[bytes, bytes]:
    import matplotlib

    matplotlib.use("Agg")
    return render_figure(pickle.loads(data), tight, dpi)


def _build_and_render(
    factory: Callable[..., Any], args: tuple[Any, ...], tight: bool, dpi: int
) -> tuple[bytes, bytes]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = factory(*args)
    try:
        return render_figure(fig, tight, dpi)
    finally:
        plt.close(fig)


def _warm_up() -> None:
    import matplotlib

    matplotlib.use("Agg")
    importlib.import_module("matplotlib.pyplot")


class FigurePool:
    """Renders matplotlib figures (two draws each: SVG and PNG, most of a
    figure-heavy report's time) in worker processes while the caller goes
    on building the next ones. ``workers``: default the environment's
    ``ARMDUET_FIGURE_WORKERS``, else 2 (at most the CPU count); 0 renders in
    this process. A figure that cannot be pickled is rendered here. The
    output is byte-identical to :meth:`Report.add_figure`'s."""

    def __init__(self, workers: int | None = None) -> None:
        if workers is None:
            env = os.environ.get("ARMDUET_FIGURE_WORKERS")
            workers = int(env) if env else min(2, os.cpu_count() or 1)
        self._pool = None
        if workers > 0:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            # spawn, not fork: the parent may hold threads (the core's, the caller's).
            self._pool = ProcessPoolExecutor(
                workers, mp_context=multiprocessing.get_context("spawn"), initializer=_warm_up
            )
            # Start the workers (their matplotlib import) now, while the caller computes.
            for _ in range(workers):
                self._pool.submit(_warm_up)

    def submit(self, fig: Any, tight: bool = True, dpi: int = 110) -> Callable[[], tuple[bytes, bytes]]:
        """Starts rendering ``fig``; returns a function giving (svg, png). The
        figure may be closed as soon as this returns."""
        data = None
        if self._pool is not None:
            try:
                data = pickle.dumps(fig)
            except (pickle.PicklingError, TypeError, AttributeError):  # a lambda, say: render it here
                data = None
        if data is None:
            done = render_figure(fig, tight, dpi)
            return lambda: done
        return self._pool.submit(_render_pickled, data, tight, dpi).result

    def submit_built(
        self, factory: Callable[..., Any], args: tuple[Any, ...], tight: bool = True, dpi: int = 110
    ) -> Callable[[], tuple[bytes, bytes]]:
        """Builds ``factory(*args)`` (a module-level function returning a
        matplotlib figure; picklable arguments) and renders it in a worker, so
        that building it costs this process nothing; returns a function
        giving (svg, png)."""
        if self._pool is None:
            done = _build_and_render(factory, args, tight, dpi)
            return lambda: done
        return self._pool.submit(_build_and_render, factory, args, tight, dpi).result

    def close(self) -> None:
        """Stops the workers (after the figures submitted)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

"""The report: one self-contained HTML file (all CSS, JavaScript, figures and
data inline; nothing is fetched when it is viewed), with every figure also
written as PNG and SVG beside it.

    rep = Report("armduet: two PUMA 560s")
    rep.add_section("Planning", "Both robots are planned ...")
    rep.add_figure(fig, "Joint 1 of robot1")        # a matplotlib figure, or a .svg/.png path
    rep.add_table("Table 6.3", columns, rows, thesis=thesis_rows)
    rep.set_scene(scene)                            # armduet.report.scene.Scene: the 3D view
    rep.write("out/report.html")
"""

from __future__ import annotations

import datetime
import html
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import armduet
from armduet.report.figures import FigurePool, render_figure
from armduet.report.markup import asset, difference, flush_figures, paragraphs, slug
from armduet.report.parts import FigureItem, ReportSection, TableItem, figure_html, scene_html, table_html
from armduet.report.scene import Scene


class Report:
    """Builder of the self-contained HTML report (see the module docstring).

    Items go into the section added last (a first section is made if none
    was added). Figures are stored when added, so a matplotlib figure may be
    closed or changed afterwards."""

    def __init__(self, title: str, subtitle: str = "") -> None:
        self.title = title
        self.subtitle = subtitle
        self._sections: list[ReportSection] = []
        self._scene: Scene | None = None
        self._names: set[str] = set()

    # ------------------------------------------------------------------ building
    def _unique(self, base: str) -> str:
        name, i = slug(base), 2
        while name in self._names:
            name, i = f"{slug(base)}_{i}", i + 1
        self._names.add(name)
        return name

    def _current(self) -> ReportSection:
        if not self._sections:
            self.add_section(self.title, "")
        return self._sections[-1]

    def add_section(self, title: str, text: str = "") -> Report:
        """Starts a section: a heading and plain text (blank lines separate
        paragraphs; lines starting "- " form a list; `code` in backticks)."""
        self._sections.append(ReportSection(title, text, self._unique("sec_" + title)))
        return self

    def add_text(self, text: str) -> Report:
        """More text in the current section."""
        self._current().items.append(("text", text))
        return self

    def add_figure(
        self,
        fig_or_path: Any,
        caption: str,
        name: str | None = None,
        *,
        tight: bool = True,
        dpi: int = 110,
        pool: FigurePool | None = None,
    ) -> Report:
        """A figure: a matplotlib Figure (stored as SVG and PNG now), or the
        path of an .svg or .png file (the other format is taken from a file of
        the same stem beside it when one exists). It is shown inline and
        written as ``figures/NAME.svg`` and ``.png`` beside the HTML.
        ``tight``: crop a matplotlib figure to its drawn area (one more draw
        per format; give False for a figure laid out already); ``dpi``: the
        PNG's resolution; ``pool``: render a matplotlib figure there (the
        caller may close it at once; :meth:`write` waits for it)."""
        svg: bytes | None = None
        png: bytes | None = None
        if isinstance(fig_or_path, (str, Path)):
            p = Path(fig_or_path)
            if p.suffix.lower() not in (".svg", ".png"):
                raise armduet.InvalidInputError(f"add_figure: {p} is neither .svg nor .png")
            if not p.exists():
                raise armduet.InvalidInputError(f"add_figure: no such file {p}")
            for ext in (".svg", ".png"):
                q = p.with_suffix(ext)
                if q.exists():
                    if ext == ".svg":
                        svg = q.read_bytes()
                    else:
                        png = q.read_bytes()
            stem = p.stem
        else:
            if not hasattr(fig_or_path, "savefig"):
                raise armduet.InvalidInputError(
                    f"add_figure: expected a matplotlib Figure or a path, got {type(fig_or_path).__name__}"
                )
            if pool is not None:
                self._current().items.append(
                    FigureItem(
                        self._unique(name or caption),
                        caption,
                        None,
                        None,
                        pool.submit(fig_or_path, tight, dpi),
                    )
                )
                return self
            svg, png = render_figure(fig_or_path, tight, dpi)
            stem = caption
        self._current().items.append(FigureItem(self._unique(name or stem), caption, svg, png))
        return self

    def add_figure_job(
        self,
        factory: Callable[..., Any],
        args: tuple[Any, ...],
        caption: str,
        name: str | None = None,
        *,
        tight: bool = True,
        dpi: int = 110,
        pool: FigurePool | None = None,
    ) -> Report:
        """As :meth:`add_figure` for the figure ``factory(*args)``, built
        (and rendered) in ``pool``'s workers when given, else here."""
        done = (pool or FigurePool(0)).submit_built(factory, args, tight, dpi)
        self._current().items.append(FigureItem(self._unique(name or caption), caption, None, None, done))
        return self

    def add_table(
        self,
        title: str,
        columns: list[str],
        rows: list[list[Any]],
        thesis: list[list[Any] | None] | None = None,
        *,
        key_columns: int = 1,
        formats: list[str | None] | None = None,
        note: str = "",
        difference: bool = False,
    ) -> Report:
        """A table. ``rows``: lists of cells, one per column. The first
        ``key_columns`` columns label a row; with ``thesis`` (one entry per
        row: the thesis's values for the other columns, or None where the
        thesis has no such row) each value column shows ours beside the
        thesis's, and with ``difference`` also ours minus the thesis's where
        both are numbers. ``formats``: a format spec per column (e.g. ".3f")."""
        for i, r in enumerate(rows):
            if len(r) != len(columns):
                raise armduet.InvalidInputError(
                    f"add_table {title!r}: row {i} has {len(r)} cells for {len(columns)} columns"
                )
        if thesis is not None:
            if len(thesis) != len(rows):
                raise armduet.InvalidInputError(
                    f"add_table {title!r}: {len(thesis)} thesis rows for {len(rows)} rows"
                )
            width = len(columns) - key_columns
            for i, t in enumerate(thesis):
                if t is not None and len(t) != width:
                    raise armduet.InvalidInputError(
                        f"add_table {title!r}: thesis row {i} has {len(t)} values for {width} columns"
                    )
        if formats is not None and len(formats) != len(columns):
            raise armduet.InvalidInputError(
                f"add_table {title!r}: {len(formats)} formats for {len(columns)} columns"
            )
        self._current().items.append(
            TableItem(
                title,
                list(columns),
                [list(r) for r in rows],
                None if thesis is None else [None if t is None else list(t) for t in thesis],
                key_columns,
                formats,
                note,
                self._unique("tab_" + title),
                difference and thesis is not None,
            )
        )
        return self

    def set_scene(self, scene: Scene, title: str = "3D view", text: str = "") -> Report:
        """The interactive 3D view (one per report), shown as a section at
        this point of the report."""
        if self._scene is None:
            self.add_section(title, text)
            self._current().items.append(("scene", None))
        self._scene = scene
        return self

    # ------------------------------------------------------------------ output

    def _resolve(self) -> None:
        """Waits for the figures a :class:`FigurePool` is rendering."""
        for s in self._sections:
            for f in s.items:
                if isinstance(f, FigureItem) and f.pending is not None:
                    f.svg, f.png = f.pending()
                    f.pending = None

    def html(self) -> str:
        """The whole page as a string."""
        self._resolve()
        now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
        toc = "".join(f'<a href="#{s.anchor}">{html.escape(s.title)}</a>' for s in self._sections)
        parts = []
        for s in self._sections:
            inner = [f'<h2 id="{s.anchor}">{html.escape(s.title)}</h2>', paragraphs(s.text)]
            figs: list[str] = []
            for item in s.items:
                if isinstance(item, FigureItem):
                    figs.append(figure_html(item))
                    continue
                flush_figures(inner, figs)
                if isinstance(item, TableItem):
                    inner.append(table_html(item))
                elif item[0] == "text":
                    inner.append(paragraphs(item[1]))
                elif item[0] == "scene":
                    inner.append(scene_html(self._scene))
            flush_figures(inner, figs)
            parts.append("<section>" + "\n".join(inner) + "</section>")
        scene_js = ""
        if self._scene is not None:
            # "</" cannot close the script element inside JSON text.
            payload = json.dumps(self._scene.to_json(), separators=(",", ":")).replace("</", "<\\/")
            scene_js = (
                f'<script type="application/json" id="armduet-scene-data">{payload}</script>\n'
                f"<script>\n{asset('viewer.js')}\n</script>"
            )
        sub = f'<p class="meta">{html.escape(self.subtitle)}</p>' if self.subtitle else ""
        return (
            '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{html.escape(self.title)}</title>"
            '<link rel="icon" href="data:,">'
            f"<style>\n{asset('style.css')}</style></head>\n<body>"
            f"<header><h1>{html.escape(self.title)}</h1>{sub}"
            f'<p class="meta">armduet {html.escape(armduet.__version__)}, written {now}. Self-contained: '
            "it needs no network.</p></header>"
            f"<nav>{toc}</nav><main>\n" + "\n".join(parts) + f"\n</main>\n{scene_js}\n</body></html>\n"
        )

    def tables(self) -> list[dict[str, Any]]:
        """Every table as plain data (title, columns, rows, thesis, and the
        differences ours minus thesis where the table shows them)."""
        out = []
        for s in self._sections:
            for t in s.items:
                if not isinstance(t, TableItem):
                    continue
                d: dict[str, Any] = {
                    "title": t.title,
                    "columns": t.columns,
                    "rows": t.rows,
                    "thesis": t.thesis,
                    "note": t.note,
                }
                if t.difference and t.thesis is not None:
                    d["difference"] = [
                        None if th is None else [difference(v, tv) for v, tv in zip(r[t.key_columns :], th)]
                        for r, th in zip(t.rows, t.thesis)
                    ]
                out.append(d)
        return out

    def write(self, path: str | Path) -> Path:
        """Writes the HTML file, ``figures/*.png|svg`` and the tables as
        ``<stem>.tables.json`` beside it; returns the HTML path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self._resolve()
        figdir = path.parent / "figures"
        for s in self._sections:
            for f in s.items:
                if isinstance(f, FigureItem):
                    figdir.mkdir(exist_ok=True)
                    if f.svg is not None:
                        (figdir / f"{f.name}.svg").write_bytes(f.svg)
                    if f.png is not None:
                        (figdir / f"{f.name}.png").write_bytes(f.png)
        from armduet import outputs

        outputs.write_json(path.with_suffix(".tables.json"), self.tables(), indent=1)
        outputs.write_text(path, self.html())
        return path

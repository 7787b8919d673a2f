"""The items of a report (figures, tables, sections) and their HTML."""

from __future__ import annotations

import base64
import html
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from armduet.report.markup import difference, format_value
from armduet.report.scene import Scene


@dataclass
class FigureItem:
    name: str
    caption: str
    svg: bytes | None
    png: bytes | None
    #: For a figure rendered by a :class:`FigurePool`: returns (svg, png) when done.
    pending: Callable[[], tuple[bytes, bytes]] | None = None


@dataclass
class TableItem:
    title: str
    columns: list[str]
    rows: list[list[Any]]
    thesis: list[list[Any] | None] | None
    key_columns: int
    formats: list[str | None] | None
    note: str
    anchor: str
    difference: bool = False


@dataclass
class ReportSection:
    title: str
    text: str
    anchor: str
    items: list[Any] = field(default_factory=list)


def figure_html(f: FigureItem) -> str:
    if f.svg is not None:
        src = "data:image/svg+xml;base64," + base64.b64encode(f.svg).decode()
    else:
        src = "data:image/png;base64," + base64.b64encode(f.png or b"").decode()
    links = "".join(
        f'<a href="figures/{f.name}.{ext}">{ext.upper()}</a>'
        for ext, data in (("png", f.png), ("svg", f.svg))
        if data is not None
    )
    return (
        f'<figure id="fig_{f.name}"><img alt="{html.escape(f.caption)}" src="{src}">'
        f"<figcaption>{html.escape(f.caption)}{links}</figcaption></figure>"
    )


def table_html(t: TableItem) -> str:
    fmt = t.formats or [None] * len(t.columns)
    head1, head2 = [], []
    for j, c in enumerate(t.columns):
        if t.thesis is not None and j >= t.key_columns:
            span = 3 if t.difference else 2
            head1.append(f'<th colspan="{span}">{html.escape(c)}</th>')
            head2.append(
                '<th>ours</th><th class="thesis">thesis</th>'
                + ('<th class="diff">ours &minus; thesis</th>' if t.difference else "")
            )
        else:
            span = ' rowspan="2"' if t.thesis is not None else ""
            head1.append(f"<th{span}>{html.escape(c)}</th>")
    body = []
    for i, r in enumerate(t.rows):
        cells = []
        th = t.thesis[i] if t.thesis is not None else None
        for j, v in enumerate(r):
            cls = ' class="key"' if j < t.key_columns else ""
            cells.append(f"<td{cls}>{html.escape(format_value(v, fmt[j]))}</td>")
            if t.thesis is not None and j >= t.key_columns:
                tv = th[j - t.key_columns] if th is not None else None
                cells.append(
                    f'<td class="thesis">{html.escape(format_value(tv, fmt[j]) if not isinstance(tv, str) else tv)}</td>'
                )
                if t.difference:
                    d = difference(v, tv)
                    cells.append(f'<td class="diff">{html.escape(format_value(d, fmt[j]))}</td>')
        body.append("<tr>" + "".join(cells) + "</tr>")
    heads = "<tr>" + "".join(head1) + "</tr>" + ("<tr>" + "".join(head2) + "</tr>" if head2 else "")
    note = f'<p class="note">{html.escape(t.note)}</p>' if t.note else ""
    return (
        f'<h3 id="{t.anchor}">{html.escape(t.title)}</h3><div class="table-wrap"><table>'
        f"<thead>{heads}</thead><tbody>{''.join(body)}</tbody></table></div>{note}"
    )


def scene_html(scene: Scene | None) -> str:
    names = scene.robots if scene else []
    # One colour per robot, up to the eight of a cell (as in viewer.js).
    colors = ["#2b6cb0", "#c05621", "#2f855a", "#6b46c1", "#b7791f", "#00838f", "#b83280", "#4a5568"]
    legend = "".join(
        f'<span style="color:{colors[i % len(colors)]}">&#9679; {html.escape(r["name"])}</span>'
        for i, r in enumerate(names)
    )
    return (
        '<div id="armduet-view"><canvas id="armduet-canvas" tabindex="0" '
        'aria-label="3D view of the workcell"></canvas>'
        '<div class="armduet-controls">'
        '<button id="armduet-play" type="button">Play</button>'
        '<div class="armduet-track"><input id="armduet-slider" type="range" min="0" max="0" step="1" value="0" '
        'aria-label="time"><div id="armduet-ticks"></div></div>'
        '<span id="armduet-time"></span><span id="armduet-status"></span>'
        '<label>speed <select id="armduet-speed"><option value="0.25">0.25x</option><option value="0.5">0.5x</option>'
        '<option value="1" selected>1x</option><option value="2">2x</option></select></label>'
        '<label>run <select id="armduet-run"></select></label></div>'
        f'<p class="note legend">{legend}<span style="color:#e53e3e">&#9679; colliding wrist spheres '
        "(red marks on the slider: colliding instants)</span></p>"
        '<p class="note">Drag to orbit, wheel to zoom, double-click to reset the view; space plays or '
        "pauses and the arrow keys step when the view has focus. Links are drawn between the DH frame "
        "origins (and the points after each d offset); the sphere is the wrist sphere about the hand-frame "
        "origin; the dashed lines are the tasks' straight-line paths; grey columns stand for the pedestals "
        "down to a floor drawn just below the lowest point.</p></div>"
    )

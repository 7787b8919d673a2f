"""Helpers the Chapter 6 sections share: the thesis line, planning, figures."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

import armduet
from armduet.plots import pyplot
from armduet.poses import SECTION_6_3_END, THESIS_END, THESIS_FLAGS, THESIS_START
from armduet.report.builder import Report
from armduet.report.figures import FigurePool

START = THESIS_START
END = THESIS_END
CORNER_END = SECTION_6_3_END
FLAGS = THESIS_FLAGS
#: Markers every 50 ms as in Figs. 6.1-6.7 (every 60 ms at 20 ms, Figs. 6.8-6.13).
MARK_EVERY_S = {0.01: 0.05, 0.02: 0.06, 0.03: 0.06}
PERIOD_COLORS = {0.01: "C0", 0.02: "C1", 0.03: "C2"}
BOUNDS = armduet.Limits.table_6_2()


def pose_m_rad(p: Sequence[float], euler_deg: Sequence[float]) -> np.ndarray:
    return np.array([*p, *np.radians(euler_deg)])


def plan_line(poses: Sequence[np.ndarray], period: float, **kwargs: Any) -> Any:
    """The thesis method from the thesis's branch; kwargs as plan_path's."""
    kwargs.setdefault("flags", FLAGS)
    return armduet.plan_path(armduet.Puma560(), list(poses), period=period, method="thesis", **kwargs)


def attempt(fn: Any, *args: Any, **kwargs: Any) -> tuple[Any, str | None]:
    """(result, None) or (None, "ErrorClass: message") for an armduet error."""
    try:
        return fn(*args, **kwargs), None
    except armduet.Error as err:
        return None, f"{type(err).__name__}: {err}"


def ordinal(n: int) -> str:
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def num(v: float, spec: str = ".3f") -> str:
    text = format(v, spec)
    return text[1:] if text.startswith("-") and float(text) == 0 else text


# --------------------------------------------------------------------- figures
def joint_figure(
    runs: Sequence[tuple[Any, str, str]],
    joint: int,
    title: str,
    marks: Sequence[tuple[float, str]] = (),
    relaxation: bool = True,
) -> Any:
    """Position (deg), velocity (deg/s) and acceleration (deg/s^2) of one
    joint against time for each (trajectory, label, colour): markers every
    50 ms (60 ms at 20 ms), relaxation points as squares, Table 6.2's
    velocity and acceleration bounds dashed, and vertical lines at ``marks``
    (time s, label) such as the thesis's printed instants."""
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(6.6, 7.4), sharex=True)
    i = joint
    vb, ab = np.degrees(BOUNDS.velocity[i]), np.degrees(BOUNDS.acceleration[i])
    for traj, label, color in runs:
        t = np.asarray(traj.t)
        phase = np.array(traj.phase)
        relax = phase == "relaxation"
        every = max(1, round(MARK_EVERY_S.get(round(traj.period, 3), 0.05) / traj.period))
        for ax, y in zip(
            axes,
            (np.degrees(traj.q[:, i]), np.degrees(traj.qd[:, i]), np.degrees(traj.qdd[:, i])),
        ):
            ax.plot(t, y, "-", color=color, lw=1.1, label=label)
            ax.plot(t[::every], y[::every], "o", color=color, ms=2.6)
            if relaxation and relax.any():
                ax.plot(t[relax], y[relax], "s", color="C3", ms=2.6)
    for ax, bound, col in zip(axes[1:], (vb, ab), (1, 2)):
        # The bound only where the curves come near it (else it flattens them).
        reach = max(
            float(np.max(np.abs(np.degrees([traj.qd, traj.qdd][col - 1][:, i])))) for traj, _, _ in runs
        )
        if reach > 0.5 * bound:
            for sign in (1, -1):
                ax.axhline(sign * bound, color="0.45", ls="--", lw=0.8)
    for t_mark, text in marks:
        for ax in axes:
            ax.axvline(t_mark, color="C3", ls=":", lw=1.0)
        axes[0].annotate(
            text,
            (t_mark, 1.0),
            xycoords=("data", "axes fraction"),
            fontsize=7,
            color="C3",
            rotation=90,
            va="top",
            ha="right",
        )
    for ax, name in zip(axes, ("position (deg)", "velocity (deg/s)", "acceleration (deg/s²)")):
        ax.set_ylabel(name, fontsize=9)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=8)
        ax.locator_params(nbins=5)
    axes[0].legend(fontsize=7, loc="best")
    axes[-1].set_xlabel(
        "time (s); squares: relaxation points; dashed: Table 6.2 bounds (where reached)", fontsize=8
    )
    axes[0].set_title(title, fontsize=10)
    # Fixed margins instead of tight_layout: a layout pass costs a full draw.
    fig.subplots_adjust(left=0.13, right=0.97, top=0.95, bottom=0.08, hspace=0.12)
    return fig


def length_figure(
    runs: Sequence[tuple[Any, str, str]],
    title: str,
    marks: Sequence[tuple[float, str]] = (),
    without_relaxation: bool = False,
) -> Any:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.6, 4.0))
    for traj, label, color in runs:
        t, length = np.asarray(traj.t), np.asarray(traj.length) * 100
        keep = np.array(traj.phase) != "relaxation" if without_relaxation else np.ones(len(t), bool)
        ax.plot(t[keep], length[keep], "-", color=color, label=label)
        every = max(1, round(0.05 / traj.period))
        ax.plot(t[keep][::every], length[keep][::every], "o", color=color, ms=2.5)
    for t_mark, text in marks:
        ax.axvline(t_mark, color="C3", ls=":", lw=1.0)
        ax.annotate(
            text, (t_mark, 0.02), xycoords=("data", "axes fraction"), fontsize=7, color="C3", rotation=90
        )
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.subplots_adjust(left=0.11, right=0.97, top=0.92, bottom=0.12)
    return fig


def path_figure(
    path: Sequence[Sequence[float]],
    ours: Sequence[tuple[str, Sequence[float]]],
    thesis: Sequence[tuple[str, Sequence[float]]],
    title: str,
    extra: Sequence[tuple[Sequence[Sequence[float]], str]] = (),
) -> Any:
    """The straight-line path (polyline through ``path``, m) in 3-D with our
    points (filled) and the thesis's printed points (hollow), labelled."""
    plt = pyplot()
    fig = plt.figure(figsize=(6.6, 5.4))
    ax = fig.add_subplot(projection="3d")
    pts = np.asarray(path) * 100
    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color="C0", lw=1.5, label="the path")
    for line, label in extra:
        e = np.asarray(line) * 100
        ax.plot(e[:, 0], e[:, 1], e[:, 2], "--", color="0.5", lw=1.0, label=label)
    for name, p in ours:
        x, y, z = np.asarray(p[:3]) * 100
        ax.scatter([x], [y], [z], color="C0", s=22)
        ax.text(x, y, z, f" {name}", fontsize=8, color="C0")
    for name, p in thesis:
        x, y, z = np.asarray(p[:3]) * 100
        ax.scatter([x], [y], [z], facecolors="none", edgecolors="C3", s=46)
        ax.text(x, y, z, f"{name}' ", fontsize=8, color="C3", ha="right")
    ax.set_xlabel("x (cm)", fontsize=8)
    ax.set_ylabel("y (cm)", fontsize=8)
    ax.set_zlabel("z (cm)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(title + "\nfilled: ours; hollow (primed): the thesis's printed points", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.subplots_adjust(left=0.02, right=0.95, top=0.9, bottom=0.04)
    return fig


# The figure pool of the report being built (set by thesis_report).
POOL: FigurePool | None = None


def add_numbered_figure(rep: Report, fig: Any, number: str, caption: str) -> None:
    if not fig.get_constrained_layout() and fig.subplotpars.left == pyplot().rcParams["figure.subplot.left"]:
        fig.subplots_adjust(left=0.12, right=0.97, top=0.92, bottom=0.12)
    rep.add_figure(
        fig,
        f"Figure {number}: {caption}",
        name=f"fig_{number.replace('.', '_')}",
        tight=False,
        dpi=90,
        pool=POOL,
    )
    pyplot().close(fig)


@dataclass
class Samples:
    """What :func:`joint_figure` reads of a trajectory, picklable (for the figure workers)."""

    t: np.ndarray
    phase: list[str]
    period: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    @classmethod
    def of(cls, traj: Any) -> Samples:
        return cls(
            np.asarray(traj.t),
            list(traj.phase),
            float(traj.period),
            np.asarray(traj.q),
            np.asarray(traj.qd),
            np.asarray(traj.qdd),
        )


def joint_set(
    rep: Report,
    first: int,
    runs: Sequence[tuple[Any, str, str]],
    what: str,
    marks: Sequence[tuple[float, str]] = (),
    note: str = "",
) -> None:
    """Six figures, one per joint, numbered 6.first .. 6.(first+5), built and
    drawn by the figure workers."""
    samples = [(Samples.of(traj), label, color) for traj, label, color in runs]
    for i in range(6):
        number = f"6.{first + i}"
        rep.add_figure_job(
            joint_figure,
            (samples, i, f"Figure {number}: joint {i + 1} {what}", list(marks)),
            f"Figure {number}: joint {i + 1} {what}{note}",
            name=f"fig_{number.replace('.', '_')}",
            tight=False,
            dpi=90,
            pool=POOL,
        )


# ------------------------------------------------------------------ sections
def why_ours_differ(rep: Report, text: str) -> None:
    rep.add_text("Why ours differ: " + text)

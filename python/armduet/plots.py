"""Figures in the style of the thesis (matplotlib, imported only when plotting).

Figs. 6.1-6.6: position, velocity and acceleration of each joint against
time; Fig. 6.7: traveled length against time.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (files only, no display), imported on first use."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, out: Path, name: str) -> list[Path]:
    paths = []
    for ext in ("png", "svg"):
        p = out / f"{name}.{ext}"
        fig.savefig(p, dpi=120, bbox_inches="tight")
        paths.append(p)
    return paths


def joint_figures(traj: Any, out_dir: str | Path, label: str = "") -> list[Path]:
    """One figure per joint (position deg, velocity deg/s, acceleration deg/s^2
    against time, relaxation points marked) and the traveled-length curve.
    Writes PNG and SVG; returns the paths."""
    plt = pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t = traj.t
    phase = np.array(traj.phase)
    relax = phase == "relaxation"
    paths: list[Path] = []
    period_ms = traj.period * 1e3
    for i in range(6):
        fig, axes = plt.subplots(3, 1, figsize=(6.5, 7.5), sharex=True)
        series = [
            (np.degrees(traj.q[:, i]), "position (deg)"),
            (np.degrees(traj.qd[:, i]), "velocity (deg/s)"),
            (np.degrees(traj.qdd[:, i]), "acceleration (deg/s²)"),
        ]
        for ax, (y, name) in zip(axes, series):
            ax.plot(t, y, "-", color="C0", lw=1.2)
            every = max(1, int(round(0.05 / traj.period)))
            ax.plot(t[::every], y[::every], "o", color="C0", ms=3)
            if relax.any():
                ax.plot(t[relax], y[relax], "s", color="C3", ms=3, label="relaxation")
                ax.legend(loc="best", fontsize=8)
            ax.set_ylabel(name)
            ax.grid(alpha=0.3)
        axes[0].set_title(
            f"Joint {i + 1} trajectory of the straight line (servo time {period_ms:g} ms){label}"
        )
        axes[-1].set_xlabel("time (s)")
        paths += save_figure(fig, out, f"joint{i + 1}")
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ax.plot(t, traj.length * 100, "-", color="C0")
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title(f"Traveled length versus time{label}")
    ax.grid(alpha=0.3)
    paths += save_figure(fig, out, "traveled_length")
    plt.close(fig)
    return paths


def collision_map_figure(
    cmap: Any,
    period: float,
    out_dir: str | Path,
    curve: Any = None,
    name: str = "collision_map",
    title: str = "Collision map",
    start: float = 0.0,
) -> list[Path]:
    """The collision map (Figs. 4.6-4.16, 6.29): servo time of robot 1 on the
    horizontal axis, traveled length of robot 2's path (cm) on the vertical;
    each instant's colliding interval(s) shaded, each region's window
    (k_s, k_e, l_s, l_e) outlined, and robot 2's traveled-length curve."""
    plt = pyplot()
    from matplotlib.patches import Rectangle

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    iv = np.asarray(cmap.intervals)
    if len(iv):
        t = start + iv[:, 0] * period
        ax.vlines(
            t, iv[:, 1] * 100, iv[:, 2] * 100, color="C3", alpha=0.35, lw=max(0.5, 300 / max(len(iv), 1))
        )
    for i, (ks, ke, ls, le) in enumerate(np.asarray(cmap.windows)):
        ax.add_patch(
            Rectangle(
                (start + ks * period, ls * 100),
                (ke - ks) * period,
                (le - ls) * 100,
                fill=False,
                ec="C3",
                lw=1.2,
                ls="--",
                label="window" if i == 0 else None,
            )
        )
    if curve is not None:
        curve = np.asarray(curve)
        ax.plot(
            start + np.arange(len(curve)) * period,
            curve * 100,
            "-",
            color="C0",
            lw=1.5,
            label="robot 2 traveled length",
        )
    ax.set_xlabel("servo time of robot 1 (s)")
    ax.set_ylabel("traveled length of robot 2 (cm)")
    ax.set_ylim(0, max(cmap.path_length * 100, 1e-6) * 1.02)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize=8)
    paths = save_figure(fig, out, name)
    plt.close(fig)
    return paths

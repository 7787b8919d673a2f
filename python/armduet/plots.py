"""Figures in the style of the thesis (matplotlib, imported only when plotting).

Figs. 6.1-6.6: position, velocity and acceleration of each joint against
time; Fig. 6.7: traveled length against time.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, out: Path, name: str) -> list[Path]:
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
    plt = _pyplot()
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
        axes[0].set_title(f"Joint {i + 1} trajectory of the straight line (servo time {period_ms:g} ms){label}")
        axes[-1].set_xlabel("time (s)")
        paths += _save(fig, out, f"joint{i + 1}")
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ax.plot(t, traj.length * 100, "-", color="C0")
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title(f"Traveled length versus time{label}")
    ax.grid(alpha=0.3)
    paths += _save(fig, out, "traveled_length")
    plt.close(fig)
    return paths

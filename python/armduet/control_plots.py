"""Figures of closed-loop runs: hand errors over time per controller, torques,
and the adaptive controller's identification (prediction error, bias
estimates, change of G). matplotlib is imported only here."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from armduet.plots import pyplot, save_figure


def tracking_figures(sims: list[Any], out_dir: str | Path) -> list[Path]:
    plt = pyplot()
    out = Path(out_dir)
    paths: list[Path] = []
    names = [r.name for r in sims[0].robots]
    for i, name in enumerate(names):
        fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        for s in sims:
            r = s.robots[i]
            axes[0].semilogy(r.t, np.maximum(r.position_error * 1e3, 1e-6), label=s.controller)
            axes[1].semilogy(r.t, np.maximum(np.degrees(r.orientation_error), 1e-7), label=s.controller)
        axes[0].set_ylabel("hand position error (mm)")
        axes[1].set_ylabel("orientation error (deg)")
        axes[1].set_xlabel("time (s)")
        axes[0].set_title(
            f"{name}: tracking errors ({sims[0].payload_kg:g} kg picked at {sims[0].pick_time:g} s, unknown)"
        )
        for ax in axes:
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=8)
        paths += save_figure(fig, out, f"errors_{name}")
        plt.close(fig)
        for s in sims:
            r = s.robots[i]
            fig, ax = plt.subplots(figsize=(7, 4))
            for j in range(6):
                ax.plot(r.t, r.torque[:, j], color=f"C{j}", label=f"joint {j + 1}")
                ax.plot(r.t, r.nominal[:, j], color=f"C{j}", ls=":", lw=0.8)
            ax.set_xlabel("time (s)")
            ax.set_ylabel("torque (N m); dotted: nominal u_n")
            ax.set_title(f"{name}: torques, {s.controller}")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, ncol=3)
            paths += save_figure(fig, out, f"torques_{name}_{s.controller}")
            plt.close(fig)
            if r.prediction_error is not None:
                fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
                pe = r.prediction_error
                axes[0].semilogy(
                    r.t[1:],
                    np.maximum(np.linalg.norm(pe[1:, :3], axis=1) * 1e3, 1e-9),
                    label="position rows (mm)",
                )
                axes[0].semilogy(
                    r.t[1:],
                    np.maximum(np.linalg.norm(pe[1:, 6:9], axis=1) * 1e3, 1e-9),
                    label="velocity rows (mm/s)",
                )
                axes[0].set_ylabel("one-step prediction error")
                axes[0].legend(fontsize=8)
                for j in range(6, 12):
                    axes[1].plot(r.t, r.bias[:, j], label=f"E{j + 1}")
                axes[1].set_ylabel("bias estimates E (velocity rows)")
                axes[1].legend(fontsize=7, ncol=3)
                axes[2].plot(r.t, r.g_change)
                axes[2].set_ylabel("|G(k) - G(0)| / |G(0)|")
                axes[2].set_xlabel("time (s)")
                axes[0].set_title(f"{name}: identification (eq. 5.32)")
                for ax in axes:
                    ax.grid(alpha=0.3)
                paths += save_figure(fig, out, f"estimates_{name}")
                plt.close(fig)
    return paths

"""Paper-style figures (matplotlib, Agg): laid out like Figs. 3–8 of the paper.

Row 1: desired (dashed) and achieved (solid) force per axis (Figs. 3–4, 10–11).
Row 2: environment velocity per axis (Figs. 5–6, 12–13).
Row 3: the diagonal of D_k (Figs. 7–8) and of K̂_e against the true stiffness.
Row 4: the sliding variable s per axis.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def paper_figure(series: Mapping[str, np.ndarray], title: str, path: str | Path) -> Path:
    """Write the figure for time series keyed like simulation.COLUMNS; return the path."""
    t = series["t"]
    fig, axes = plt.subplots(4, 2, figsize=(11, 12), sharex=True)
    for j, ax_name in enumerate("xy"):
        a = axes[0, j]
        a.plot(t, series[f"Fd_{ax_name}"], "k--", lw=1.2, label="desired $F_d$")
        a.plot(t, series[f"F_{ax_name}"], "C0", lw=1.0, label="achieved $F_s$")
        a.set_ylabel(f"force {ax_name} (N)")
        a.legend(loc="lower right")
        a.set_title(f"Desired and achieved force along {ax_name}")
        a = axes[1, j]
        a.plot(t, series[f"dxe_{ax_name}"], "C1", lw=1.0)
        a.set_ylabel(f"$\\dot x_e$ {ax_name} (m/s)")
        a.set_title(f"Velocity of the environment along {ax_name}")
        a = axes[3, j]
        a.plot(t, series[f"s_{ax_name}"], "C4", lw=1.0)
        a.set_ylabel(f"$s_{ax_name}$ (N/s)")
        a.set_xlabel("time (s)")
        a.set_title(f"Sliding variable along {ax_name}")
    a = axes[2, 0]
    a.plot(t, series["Dk_11"], "C2", label="$d_{k,11}$")
    a.plot(t, series["Dk_22"], "C3", label="$d_{k,22}$")
    a.set_ylabel("$D_k$ diagonal (–)")
    a.set_title("Stiffness uncertainty bound $D_k$")
    a.legend()
    a = axes[2, 1]
    a.plot(t, series["Khat_11"], "C2", label="$\\hat k_{11}$")
    a.plot(t, series["Khat_22"], "C3", label="$\\hat k_{22}$")
    if "K_11" in series:
        a.plot(t, series["K_11"], "k:", label="true $k_{11}$")
        a.plot(t, series["K_22"], "k-.", lw=0.8, label="true $k_{22}$")
    a.set_ylabel("stiffness (N/m)")
    a.set_yscale("symlog", linthresh=100.0)
    a.set_title("Estimated stiffness $\\hat K_e$ diagonal")
    a.legend()
    for a in axes.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    titles = [a.get_title() for a in axes.flat]
    fig.savefig(path, dpi=90, metadata={"Description": "panels: " + " | ".join(titles)})
    plt.close(fig)
    return path

"""Paper-style figures (matplotlib, Agg): laid out like Figs. 3–8 of the paper, plus the
panels a control engineer zooms into.

Row 1: desired (dashed) and achieved (solid) force per axis (Figs. 3–4, 10–11).
Row 2: tracking error F_s − F_d per axis in % of the reference's scale (|F_d| of a
set-point, the amplitude of a sine), zoomed on its second half.
Row 3: environment velocity per axis (Figs. 5–6, 12–13).
Row 4: the diagonal of D_k (Figs. 7–8) and of K̂_e against the true stiffness.
Row 5: K̂_e's error ‖K̂_e − K_e‖/‖K_e‖ (%, log scale) and the joint efforts.
Row 6: the sliding variable s per axis.
With an approach (docs/contact.md) every panel shades the task's phases and marks the
plant's first contact.
Every figure carries ``sliding_force`` in its metadata (outputs.is_ours recognises it).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

from sliding_force.core.kernel.layout import PH_FORCE, PHASES  # noqa: E402

CREATOR = f"sliding_force (matplotlib {matplotlib.__version__})"


def save_figure(fig: plt.Figure, path: str | Path, description: str = "", dpi: int = 90
                ) -> Path:
    """Save with the project's mark in the metadata (PNG Software, PDF/SVG Creator)."""
    path = Path(path)
    fmt = path.suffix.lower().lstrip(".") or "png"
    meta = ({"Software": CREATOR, "Description": description} if fmt == "png"
            else {"Creator": CREATOR, "Subject" if fmt == "pdf" else "Description": description})
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, format=fmt, metadata=meta)
    return path


def _pct(v: float, _pos: object = None) -> str:
    return f"{v:g} %"


def _force_error(a: plt.Axes, t: np.ndarray, F: np.ndarray, Fd: np.ndarray,
                 scale: float | None) -> None:
    """The tracking error F − F_d in % of ``scale`` (N; None: the last finite |F_d|), on its
    own scale: the y range fits the second half."""
    if scale is None:
        held = Fd[np.isfinite(Fd)]
        scale = abs(float(held[-1])) if len(held) else 0.0
    if not scale:
        a.text(0.5, 0.5, "no F_d to scale by", ha="center", transform=a.transAxes)
        return
    err = 100.0 * (F - Fd) / scale
    a.plot(t, err, "C0", lw=0.8)
    late = err[t >= t[-1] / 2] if len(t) else err
    late = late[np.isfinite(late)]
    if len(late):
        lim = max(1.5 * float(np.max(np.abs(late))), 1e-4)
        a.set_ylim(-lim, lim)
    a.yaxis.set_major_formatter(FuncFormatter(_pct))


def _stiffness_error(a: plt.Axes, t: np.ndarray, series: Mapping[str, np.ndarray]) -> None:
    ij = ("11", "12", "21", "22")
    if not all(f"K_{k}" in series and f"Khat_{k}" in series for k in ij):
        return
    est = np.column_stack([series[f"Khat_{k}"] for k in ij])
    tru = np.column_stack([series[f"K_{k}"] for k in ij])
    with np.errstate(invalid="ignore", divide="ignore"):
        err = 100.0 * np.linalg.norm(est - tru, axis=1) / np.linalg.norm(tru, axis=1)
    ok = np.isfinite(err)
    if not ok.any():
        a.text(0.5, 0.5, "no K̂_e or true K_e in the data", ha="center", transform=a.transAxes)
        return
    shown = np.maximum(err[ok], 1e-6)
    a.semilogy(t[ok], shown, "C2", lw=1.0)
    decades = np.log10(float(np.max(shown)) / float(np.min(shown)))
    subs = (1.0,) if decades > 3 else (1.0, 2.0, 5.0)  # a label per decade, or 1-2-5
    a.yaxis.set_major_locator(LogLocator(base=10.0, subs=subs, numticks=12))
    a.yaxis.set_major_formatter(FuncFormatter(_pct))
    a.yaxis.set_minor_formatter(NullFormatter())


PHASE_COLOURS = {"approach": "0.85", "retract": "#fdd0a2", "missed": "#fcbba1"}


def _phases(axes: np.ndarray, series: Mapping[str, np.ndarray]) -> None:
    """The task's phases (kernel/task.py) as shaded spans on every panel (contact, the
    force law, unshaded), and the plant's first contact as a dotted line; nothing for a
    run without an approach (every sample in phase ``force``)."""
    if "task_phase" not in series:
        return
    t, ph = series["t"], np.nan_to_num(series["task_phase"], nan=PH_FORCE)
    if not (ph != PH_FORCE).any():
        return
    cuts = [0, *(np.flatnonzero(np.diff(ph)) + 1), len(t)]
    seen: set[str] = set()
    for a0, a1 in zip(cuts[:-1], cuts[1:], strict=True):
        name = PHASES[int(ph[a0])]
        colour = PHASE_COLOURS.get(name)
        if colour is None:
            continue
        end = t[a1] if a1 < len(t) else t[-1]
        for k, a in enumerate(axes.flat):
            a.axvspan(t[a0], end, color=colour, alpha=0.5, lw=0,
                      label=name if k == 0 and name not in seen else None)
        seen.add(name)
    if "contact_x" in series:
        touch = np.flatnonzero(np.nan_to_num(np.maximum(series["contact_x"],
                                                        series["contact_y"])) > 0.5)
        if len(touch):
            for k, a in enumerate(axes.flat):
                a.axvline(t[touch[0]], color="k", ls=":", lw=0.8,
                          label="first contact" if k == 0 else None)


def paper_figure(series: Mapping[str, np.ndarray], title: str, path: str | Path,
                 scale: tuple[float, float] | None = None) -> Path:
    """Write the figure for time series keyed like simulation.COLUMNS; return the path.
    ``scale`` (N per axis): what the tracking error is a percentage of (the reference's
    ``scale()``; default the last |F_d|)."""
    t = series["t"]
    fig, axes = plt.subplots(6, 2, figsize=(11, 17), sharex=True)
    for j, ax_name in enumerate("xy"):
        a = axes[0, j]
        a.plot(t, series[f"Fd_{ax_name}"], "k--", lw=1.2, label="desired $F_d$")
        a.plot(t, series[f"F_{ax_name}"], "C0", lw=1.0, label="achieved $F_s$")
        a.set_ylabel(f"force {ax_name} (N)")
        a.legend(loc="lower right")
        a.set_title(f"Desired and achieved force along {ax_name}")
        a = axes[1, j]
        _force_error(a, t, series[f"F_{ax_name}"], series[f"Fd_{ax_name}"],
                     None if scale is None else scale[j])
        a.set_ylabel("$F_s - F_d$ (% of the scale)")
        a.set_title(f"Tracking error along {ax_name} (zoomed on the second half)")
        a = axes[2, j]
        a.plot(t, series[f"dxe_{ax_name}"], "C1", lw=1.0)
        a.set_ylabel(f"$\\dot x_e$ {ax_name} (m/s)")
        a.set_title(f"Velocity of the environment along {ax_name}")
        a = axes[5, j]
        a.plot(t, series[f"s_{ax_name}"], "C4", lw=1.0)
        a.set_ylabel(f"$s_{ax_name}$ (N/s)")
        a.set_xlabel("time (s)")
        a.set_title(f"Sliding variable along {ax_name}")
    a = axes[3, 0]
    a.plot(t, series["Dk_11"], "C2", label="$d_{k,11}$")
    a.plot(t, series["Dk_22"], "C3", label="$d_{k,22}$")
    a.set_ylabel("$D_k$ diagonal (–)")
    a.set_title("Stiffness uncertainty bound $D_k$")
    a.legend()
    a = axes[3, 1]
    a.plot(t, series["Khat_11"], "C2", label="$\\hat k_{11}$")
    a.plot(t, series["Khat_22"], "C3", label="$\\hat k_{22}$")
    if "K_11" in series:
        a.plot(t, series["K_11"], "k:", label="true $k_{11}$")
        a.plot(t, series["K_22"], "k-.", lw=0.8, label="true $k_{22}$")
    a.set_ylabel("stiffness (N/m)")
    a.set_yscale("symlog", linthresh=100.0)
    a.set_title("Estimated stiffness $\\hat K_e$ diagonal")
    a.legend()
    a = axes[4, 0]
    _stiffness_error(a, t, series)
    a.set_ylabel("$\\|\\hat K_e - K_e\\| / \\|K_e\\|$")
    a.set_title("Stiffness estimate error (log scale)")
    a = axes[4, 1]
    a.plot(t, series["tau_1"], "C5", lw=0.8, label="$\\tau_1$")
    a.plot(t, series["tau_2"], "C6", lw=0.8, label="$\\tau_2$")
    a.set_ylabel("effort (N·m)")
    a.set_title("Joint efforts")
    a.legend(loc="upper right")
    _phases(axes, series)
    axes[0, 0].legend(loc="lower right", fontsize=8)
    for a in axes.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    titles = [a.get_title() for a in axes.flat]
    path = save_figure(fig, path, "panels: " + " | ".join(titles))
    plt.close(fig)
    return path

"""PNG maps of a sweep (matplotlib, Agg): one figure per metric, one panel per controller.

Cells are the spec's map axes (default stiffness × damping). Where the sweep has other
dimensions, a cell shows the worst value over them (largest error, settling time and
chattering; least stable; smallest margin). Metrics take the worse of the two axes. With a
``margin:`` section two more maps show |log10| of the factor the key survives (down, up).
A random sample is drawn as a scatter instead. Dark cells: diverged (and, for settling,
not settled; for the contact's maps, no contact). A unilateral contact's sweep adds three
maps: the peak force after the first contact over |F_d|, the bounces, and the time from
the first contact to the 2 % band.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from .spec import STABILITY, SweepSpec

METRICS: dict[str, tuple[str, str]] = {
    # name: (title, scale)
    "steady_state_error": ("steady-state error, % of F_d (log10)", "log"),
    "settling_time": ("2 % settling time, s", "linear"),
    "chattering": ("chattering, peak-to-peak N (log10)", "log"),
    "stability": ("stability", "class"),
}
# a unilateral contact's (core/metrics.ContactStream), drawn when the rows have them
CONTACT_METRICS: dict[str, tuple[str, str]] = {
    "contact_overshoot": ("peak force after the first contact over |F_d|, % (log10)", "log"),
    "contact_bounces": ("contact losses after the first contact (bounces)", "linear"),
    "contact_settling": ("first contact to the 2 % band, s", "linear"),
}
CONTACT_COLUMN = {"contact_overshoot": "contact_overshoot_pct",
                  "contact_bounces": "contact_bounces", "contact_settling": "contact_settling_s"}
FLOOR = {"steady_state_error": 1e-6, "chattering": 1e-6, "contact_overshoot": 0.1}
MARGINS = ("margin_down", "margin_up")   # shown when the spec has a margin: section
LEAST_IS_WORST = ("stability", *MARGINS)


def _value(metric: str, r: dict[str, Any]) -> float:
    """The worse axis; NaN where it does not exist (diverged, not settled)."""
    if metric == "stability":
        return float(STABILITY.index(r["stability"]))
    if metric in MARGINS:
        v = _num(r.get(metric))
        return abs(math.log10(v)) if v > 0 else math.nan
    if metric in CONTACT_COLUMN:
        v = _num(r.get(CONTACT_COLUMN[metric]))
        if _truthy(r.get("diverged")) or math.isnan(v):
            return math.nan
        return math.log10(max(v, FLOOR[metric])) if metric in FLOOR else v
    cols = {"steady_state_error": ("sse_x_pct", "sse_y_pct"),
            "settling_time": ("settling_x_s", "settling_y_s"),
            "chattering": ("chattering_x_N", "chattering_y_N")}[metric]
    vals = [r.get(c) for c in cols]
    if r.get("diverged") or any(v is None or v == "" for v in vals):
        return math.nan
    v = max(float(x) for x in vals)
    if metric in FLOOR:
        v = math.log10(max(v, FLOOR[metric]))
    return v


def _worse(metric: str, a: float, b: float) -> float:
    if math.isnan(a) or math.isnan(b):
        return math.nan if metric != "stability" else min(x for x in (a, b) if not math.isnan(x))
    return min(a, b) if metric in LEAST_IS_WORST else max(a, b)


def _truthy(v: Any) -> bool:
    """A row's boolean: True, or "True" read back from results.csv."""
    return v is True or v == "True"


def _num(v: Any) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def write_maps(spec: SweepSpec, rows: list[dict[str, Any]], out: str | Path,
               dpi: int = 80) -> dict[str, Path]:
    """Write ``out/<metric>.png`` for the four metrics (and the contact's three where the
    rows have a first contact); returns their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    labels = list(dict.fromkeys(r["controller"] for r in rows))
    xn, yn = spec.map_x, spec.map_y
    xs = sorted({_num(r.get(xn)) for r in rows} - {math.nan}, key=float)
    ys = sorted({_num(r.get(yn)) for r in rows} - {math.nan}, key=float)
    xs = [x for x in xs if not math.isnan(x)]
    ys = [y for y in ys if not math.isnan(y)]
    written: dict[str, Path] = {}
    n = len(labels)
    cols = min(n, 4)
    nrows = math.ceil(n / cols)
    metrics = dict(METRICS)
    if any(r.get("first_contact_s") not in (None, "") for r in rows):
        metrics.update(CONTACT_METRICS)
    if spec.margin:
        for m, way in zip(MARGINS, ("down", "up"), strict=True):
            if any(r.get(m) not in (None, "") for r in rows):
                metrics[m] = (f"margin: {spec.margin.key} scaled {way} by 10^x before "
                              "divergence", "log")
    for metric, (title, scale) in metrics.items():
        fig, axs = plt.subplots(nrows, cols, figsize=(3.6 * cols + 0.8, 3.0 * nrows + 0.6),
                                squeeze=False, sharex=True, sharey=True)
        if scale == "class":
            cmap = ListedColormap(["#b2182b", "#f4a582", "#4393c3"])
            norm = BoundaryNorm([-0.5, 0.5, 1.5, 2.5], 3)
        else:
            cmap = plt.get_cmap("viridis").copy()
            norm = None
        cmap = cmap.with_extremes(bad="0.2")
        vals_all = [_value(metric, r) for r in rows]
        finite = [v for v in vals_all if not math.isnan(v)]
        vmin, vmax = (min(finite), max(finite)) if finite else (0.0, 1.0)
        if metric == "settling_time":
            vmin = 0.0
        if vmax <= vmin:
            vmax = vmin + 1.0
        im = None
        for k, label in enumerate(labels):
            ax = axs[k // cols][k % cols]
            mine = [(r, v) for r, v in zip(rows, vals_all, strict=True) if r["controller"] == label]
            if spec.random or not xs or not ys:
                px = [_num(r.get(xn)) for r, _ in mine]
                py = [_num(r.get(yn)) for r, _ in mine]
                im = ax.scatter(px, py, c=[v for _, v in mine], cmap=cmap, norm=norm,
                                vmin=None if norm else vmin, vmax=None if norm else vmax,
                                plotnonfinite=True, s=18, edgecolors="none")
                if xs and min(xs) > 0 and max(xs) / min(xs) > 50:
                    ax.set_xscale("log")
                if ys and min(ys) > 0 and max(ys) / min(ys) > 50:
                    ax.set_yscale("log")
            else:
                grid = np.full((len(ys), len(xs)), np.nan)
                seen = np.zeros_like(grid, dtype=bool)
                for r, v in mine:
                    i, j = ys.index(_num(r.get(yn))), xs.index(_num(r.get(xn)))
                    grid[i, j] = v if not seen[i, j] else _worse(metric, grid[i, j], v)
                    seen[i, j] = True
                im = ax.imshow(np.ma.masked_invalid(grid), origin="lower", aspect="auto",
                               cmap=cmap, norm=norm, vmin=None if norm else vmin,
                               vmax=None if norm else vmax, interpolation="nearest")
                for i in range(len(ys)):
                    for j in range(len(xs)):
                        v = grid[i, j]
                        if scale == "class":
                            txt = STABILITY[int(v)][:3] if not math.isnan(v) else ""
                        else:
                            txt = "—" if math.isnan(v) else f"{v:.1f}" if scale == "log" else (
                                f"{v:.2g}")
                        ax.text(j, i, txt, ha="center", va="center", fontsize=6,
                                color="w" if math.isnan(v) or scale != "class" else "k")
                ax.set_xticks(range(len(xs)), [f"{x:.3g}" for x in xs], rotation=45,
                              fontsize=7)
                ax.set_yticks(range(len(ys)), [f"{y:.3g}" for y in ys], fontsize=7)
            ax.set_title(label, fontsize=9)
            if k // cols == nrows - 1:
                ax.set_xlabel(_unit_label(xn), fontsize=8)
            if k % cols == 0:
                ax.set_ylabel(_unit_label(yn), fontsize=8)
        for k in range(n, nrows * cols):
            axs[k // cols][k % cols].axis("off")
        fig.suptitle(f"{spec.name}: {title}", fontsize=10)
        if im is not None:
            cb = fig.colorbar(im, ax=axs, shrink=0.85, pad=0.02)
            if scale == "class":
                cb.set_ticks([0, 1, 2], labels=list(STABILITY))
            cb.ax.tick_params(labelsize=7)
        path = out / f"{metric}.png"
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
        written[metric] = path
    return written


def _unit_label(name: str) -> str:
    from sliding_force.core.schema import BY_NAME

    spec = BY_NAME.get(name)
    return f"{name} ({spec.unit})" if spec and spec.unit else name

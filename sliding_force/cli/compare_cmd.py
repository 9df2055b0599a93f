"""`sliding-force compare SCENARIO`: one scenario at several control rates and in continuous
time, one table of the metrics and one overlay figure (issue 7, ERRATA 11).

Each sampled run is ``simulation.simulate(scenario, control_rate=r)`` (the plant's RK4 step
is min(integration_step, 1/r)); ``--continuous`` adds ``continuous.simulate_continuous``
(the law of eqs. 4–18 and the estimator of eqs. 24–34 inside the ODE right-hand side).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from pathlib import Path
from typing import Any

import yaml

from ..analysis.figures import save_figure
from ..analysis.report import check_claims
from ..core import simulation
from ..core.continuous import METHODS, simulate_continuous
from ..core.scenario import Scenario, ScenarioError, load_scenario
from ..core.simulation import SimResult
from . import outputs
from .exits import verdict
from .flags import number_flag, rates_flag, scenario_flag

SCENARIO_DIRS = (Path("config/scenarios"), Path(__file__).resolve().parents[2] / "config/scenarios")
MAX_PLOT_POINTS = 20000


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``compare`` and return its parser."""
    p = subparsers.add_parser(
        "compare", help="run a scenario at several control rates and in continuous time",
        description="Run one scenario sampled at each rate (and, with --continuous, with the "
        "law inside the integrator), print one table of the metrics and write one overlay "
        "figure.",
    )
    p.add_argument("scenario", help="scenario file, or a name in config/scenarios/")
    p.add_argument("--rates", type=rates_flag, default=[1000.0, 10000.0],
                   help="comma-separated control rates, Hz (default 1000,10000)")
    p.add_argument("--continuous", action="store_true",
                   help="add the continuous-time run (law evaluated inside the ODE)")
    p.add_argument("--duration", type=scenario_flag("simulation.duration"), default=None,
                   help="model time, s (> 0)")
    p.add_argument("--json", action="store_true", help="print a JSON list of the summaries")
    p.add_argument("--out", type=Path, default=None,
                   help="figure directory (default out/compare_<scenario>/)")
    p.add_argument("--method", choices=tuple(METHODS), default="Radau",
                   help="stiff solver of the continuous run (default Radau)")
    p.add_argument("--max-wall", type=number_flag(min=0.0, exclusive_min=True), default=120.0,
                   help="wall-time limit of the continuous run, s (default 120)")
    p.add_argument("--set", dest="overrides", action="append", default=[],
                   metavar="NAME=VALUE", help="override a dotted scenario value (YAML value)")
    p.add_argument("--no-plot", action="store_true", help="skip the figure")
    p.add_argument("--force", action="store_true", help="replace this project's earlier "
                   "figure in --out (never anything else)")
    return p


def resolve_scenario(name: str) -> Path:
    """A path as given, else config/scenarios/<name>[.yaml] (cwd, then the source tree)."""
    path = Path(name)
    if path.is_file():
        return path
    for d in SCENARIO_DIRS:
        for cand in (d / name, d / f"{name}.yaml"):
            if cand.is_file():
                return cand
    raise ScenarioError(f"{name}: no such scenario file (looked in . and config/scenarios/)")


def _parse_overrides(items: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ScenarioError(f"--set {item}: expected NAME=VALUE")
        key, value = item.split("=", 1)
        parsed: Any = yaml.safe_load(value)
        if isinstance(parsed, str):  # YAML 1.1 reads "1e-4" as a string
            with contextlib.suppress(ValueError):
                parsed = float(parsed)
        out[key.strip()] = parsed
    return out


def run_all(scenario: Scenario, rates: list[float], continuous: bool,
            duration: float | None, method: str = "Radau",
            max_wall_s: float = 120.0) -> list[tuple[str, SimResult]]:
    """(label, result) per sampled rate, then the continuous run if asked for."""
    runs = [(f"{r:g} Hz", simulation.simulate(scenario, duration, control_rate=r)) for r in rates]
    if continuous:
        runs.append(("continuous", simulate_continuous(scenario, duration, method=method,
                                                       max_wall_s=max_wall_s)))
    return runs


def _fmt(v: Any, spec: str = ".3g") -> str:
    return "-" if v is None else format(v, spec)


def _claims_missed(s: dict[str, Any], claims: dict[str, Any]) -> str:
    """The claims a run does not meet, short names; "all met" or "-" without claims.
    D_k_final is shown in its own column, not judged (the paper gives no tolerance)."""
    met = check_claims(s, {k: v for k, v in claims.items() if k != "D_k_final"})
    if not met:
        return "-"
    missed = [k.removesuffix("_pct").removesuffix("_s") for k, v in met.items() if v is False]
    return ", ".join(missed) if missed else "all met"


def table(labels: list[str], summaries: list[dict[str, Any]],
          claims: dict[str, Any] | None = None) -> str:
    """One row per run: divergence, per-axis metrics (x/y), stiffness error, final D_k
    diagonal, wall time and, with ``claims``, the claims not met."""
    head = ("run", "diverged", "sse % x/y", "settle s x/y", "overshoot % x/y",
            "chatter N x/y", "K err %", "D_k x/y", "wall s")
    if claims is not None:
        head = (*head, "claims not met")
    rows = [head]
    for label, s in zip(labels, summaries, strict=True):
        ax = s["axes"]

        def pair(key: str, ax: list[dict[str, Any]] = ax) -> str:
            return f"{_fmt(ax[0][key])}/{_fmt(ax[1][key])}"

        div = f"yes @ {s['diverged_at_s']:.4g} s" if s["diverged"] else "no"
        dk = s.get("uncertainty_bound") if s.get("estimator_enabled") else None
        row = (label, div, pair("steady_state_error_pct"), pair("settling_time_s"),
               pair("overshoot_pct"), pair("chattering_pp_N"),
               _fmt(s["stiffness_error_pct"]),
               f"{_fmt(dk[0][0])}/{_fmt(dk[1][1])}" if dk else "-",
               f"{s['wall_time_s']:.2f}")
        if claims is not None:
            row = (*row, _claims_missed(s, claims))
        rows.append(row)
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
             for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def plot(runs: list[tuple[str, SimResult]], path: Path, title: str) -> Path:
    """Overlay figure: force per axis, environment velocity per axis, K̂_e diagonal."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    panels = (("F_{}", "force {} (N)"), ("dxe_{}", "env. velocity {} (m/s)"),
              ("Khat_{}", "K̂_e {} (N/m)"))
    for label, res in runs:
        if len(res.data) == 0:
            continue
        stride = max(1, len(res.data) // MAX_PLOT_POINTS)
        t = res.col("t")[::stride]
        for j, ax in enumerate("xy"):
            idx = "11" if ax == "x" else "22"
            for i, (col, _) in enumerate(panels):
                name = col.format(idx if col.startswith("Khat") else ax)
                axes[i][j].plot(t, res.col(name)[::stride], lw=0.9, label=label)
    ref = runs[0][1]
    if len(ref.data):
        for j, ax in enumerate("xy"):
            axes[0][j].plot(ref.col("t"), ref.col(f"Fd_{ax}"), "k--", lw=0.8, label="F_d")
            idx = "11" if ax == "x" else "22"
            axes[2][j].plot(ref.col("t"), ref.col(f"K_{idx}"), "k--", lw=0.8, label="K_e")
    for i, (_, ylabel) in enumerate(panels):
        for j, ax in enumerate("xy"):
            axes[i][j].set_ylabel(ylabel.format(ax if i < 2 else ("11" if ax == "x" else "22")))
            axes[i][j].grid(True, alpha=0.3)
    for j in range(2):
        axes[2][j].set_xlabel("t (s)")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path, title, dpi=110)
    plt.close(fig)
    return path


def main(args: argparse.Namespace) -> int:
    """Run, print the table (or JSON with --json), write the figure; exit 0 if every run
    completed and met the scenario's claims, 3 if one diverged or missed one."""
    # a ScenarioError is one line, exit 2 (cli/main.py)
    scenario = load_scenario(resolve_scenario(args.scenario),
                             _parse_overrides(getattr(args, "overrides", []) or []))
    plot_to = None
    if not getattr(args, "no_plot", False):
        out = args.out if args.out is not None else Path("out") / f"compare_{scenario.name}"
        plot_to = out / f"compare_{scenario.name}.png"
        outputs.check_targets([plot_to], getattr(args, "force", False) or args.out is None)
    runs = run_all(scenario, args.rates, args.continuous, args.duration,
                   getattr(args, "method", "Radau"), getattr(args, "max_wall", 120.0))
    summaries = []
    for label, res in runs:
        s = simulation.summary(res)
        s["run"] = label
        if label != "continuous":
            s["control"] = "sampled"
        s["claims_met"] = check_claims(s, scenario.claims)
        summaries.append(s)
    labels = [label for label, _ in runs]
    if args.json:
        print(json.dumps(summaries, indent=2, default=float))
    else:
        print(f"{scenario.name}: {len(runs)} runs")
        print(table(labels, summaries, scenario.claims))
        for label, s in zip(labels, summaries, strict=True):
            if s["diverged"]:
                print(f"  {label}: {s['divergence_reason']}")
    if plot_to is not None:
        with outputs.atomic_file(plot_to) as tmp:
            plot(runs, tmp, f"{scenario.name}: " + ", ".join(labels))
        print(f"figure written to {plot_to}", file=sys.stderr if args.json else sys.stdout)
    return max(verdict(s, scenario.claims) for s in summaries)

"""The metrics table printed by `simulate` and `run`, next to the scenario's claims."""

from __future__ import annotations

from typing import Any


def _fmt(v: float | None, digits: int = 4) -> str:
    return "—" if v is None else f"{v:.{digits}g}"


def check_claims(summary: dict[str, Any], claims: dict[str, Any]) -> dict[str, bool | None]:
    """Which claims the run meets (None where the run has no value to compare)."""
    axes = summary["axes"]
    out: dict[str, bool | None] = {}

    def worst(key: str, scale: float = 1.0) -> float | None:
        vals = [a[key] for a in axes]
        if any(v is None for v in vals):
            return None
        return max(v * scale / max(abs(a["desired_N"]), 1e-12) if scale != 1.0 else v
                   for v, a in zip(vals, axes, strict=True))

    if summary.get("incomplete"):  # data missing: nothing can be said to be met
        return {k: None for k in claims if k not in ("source", "D_k_final")}
    if summary["diverged"]:
        return {k: False for k in claims if k != "source"}
    if "steady_state_error_pct" in claims:
        v = worst("steady_state_error_pct")
        out["steady_state_error_pct"] = None if v is None else v < claims["steady_state_error_pct"]
    if "settling_time_s" in claims:
        v = worst("settling_time_s")
        out["settling_time_s"] = False if v is None else v <= claims["settling_time_s"]
    if "chattering_pct" in claims:
        v = worst("chattering_pp_N", 100.0)
        out["chattering_pct"] = None if v is None else v < claims["chattering_pct"]
    if "stiffness_error_pct" in claims:  # the worst of the last window, not the last sample
        v = summary.get("stiffness_error_max_pct", summary.get("stiffness_error_pct"))
        out["stiffness_error_pct"] = None if v is None else v < claims["stiffness_error_pct"]
    return out


def claims_met(summary: dict[str, Any], checks: dict[str, bool | None]) -> bool:
    """True if the run completed (no divergence, complete data) and no checked claim failed;
    a claim that could not be checked on incomplete data does not count as met."""
    if summary["diverged"] or summary.get("incomplete"):
        return False
    return not any(v is False for v in checks.values())


def format_table(summary: dict[str, Any], claims: dict[str, Any] | None = None) -> str:
    """A plain-text table: one row per metric, columns x, y, claim, met."""
    claims = claims or {}
    checks = check_claims(summary, claims)
    ax = summary["axes"]
    rows: list[tuple[str, str, str, str, str]] = []

    def mark(key: str) -> str:
        v = checks.get(key)
        unknown = "unverified" if summary.get("incomplete") else "—"
        return "" if key not in checks else {True: "met", False: "NOT met", None: unknown}[v]

    def pct_of_desired(a: dict[str, Any]) -> float | None:
        c = a["chattering_pp_N"]
        return None if c is None or a["desired_N"] == 0 else 100.0 * c / abs(a["desired_N"])

    rows.append(("steady-state error (%)", _fmt(ax[0]["steady_state_error_pct"]),
                 _fmt(ax[1]["steady_state_error_pct"]),
                 f"< {claims['steady_state_error_pct']}" if "steady_state_error_pct" in claims
                 else "", mark("steady_state_error_pct")))
    rows.append(("2 % settling time (s)", _fmt(ax[0]["settling_time_s"]),
                 _fmt(ax[1]["settling_time_s"]),
                 f"<= {claims['settling_time_s']}" if "settling_time_s" in claims else "",
                 mark("settling_time_s")))
    rows.append(("overshoot (%)", _fmt(ax[0]["overshoot_pct"]), _fmt(ax[1]["overshoot_pct"]),
                 "", ""))
    rows.append(("chattering p-p (N)", _fmt(ax[0]["chattering_pp_N"]),
                 _fmt(ax[1]["chattering_pp_N"]), "", ""))
    rows.append(("chattering (% of F_d)", _fmt(pct_of_desired(ax[0])), _fmt(pct_of_desired(ax[1])),
                 f"< {claims['chattering_pct']}" if "chattering_pct" in claims else "",
                 mark("chattering_pct")))
    env = summary.get("environment_oscillation")
    if env:
        mm = [None if e["velocity_pp_mps"] is None else 1e3 * e["velocity_pp_mps"] for e in env]
        rows.append(("env. velocity ẋ_e p-p (mm/s)", _fmt(mm[0]), _fmt(mm[1]), "", ""))
        rows.append(("env. oscillation (Hz)", _fmt(env[0]["frequency_hz"], 3),
                     _fmt(env[1]["frequency_hz"], 3), "", ""))
    tau = summary.get("effort_pp_Nm")
    if tau:
        rows.append(("effort p-p, joints 1/2 (N·m)", _fmt(tau[0]), _fmt(tau[1]), "", ""))
    K, D = summary.get("stiffness_estimate"), summary.get("uncertainty_bound")
    if summary.get("estimator_enabled") and K is not None:
        rows.append(("final K̂_e diagonal (N/m)", _fmt(K[0][0], 7), _fmt(K[1][1], 7), "", ""))
        if summary.get("stiffness_error_pct") is not None:
            rows.append(("K̂_e error, last (% of ‖K_e‖)", _fmt(summary["stiffness_error_pct"]),
                         "", "", ""))
        if summary.get("stiffness_error_max_pct") is not None:
            rows.append(("K̂_e error, mean/max (%)", _fmt(summary["stiffness_error_mean_pct"]),
                         _fmt(summary["stiffness_error_max_pct"]),
                         f"max < {claims['stiffness_error_pct']}"
                         if "stiffness_error_pct" in claims else "",
                         mark("stiffness_error_pct")))
        if D is not None:
            dk = claims.get("D_k_final")
            rows.append(("final D_k diagonal", _fmt(D[0][0]), _fmt(D[1][1]),
                         f"{dk[0]}, {dk[1]}" if dk else "", "reported" if dk else ""))
    head = ("metric", "x", "y", "claim", "")
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(5)]
    lines = []
    status = "completed"
    if summary["diverged"]:
        why = summary["divergence_reason"]
        status = f"DIVERGED at t = {summary['diverged_at_s']:.4g} s ({why})"
    if summary.get("incomplete"):
        status = "INCOMPLETE DATA, claims unverified"
    wall = summary.get("wall_time_s") or 0.0  # 0: unknown (a run read back from a bag)
    lines.append(f"{summary['scenario']}: {summary['duration_s']:.4g} s of model time at "
                 f"{summary['control_rate_hz']:g} Hz, {status}"
                 + (f", wall {wall:.3g} s" if wall > 0 else ""))
    lines += [f"incomplete: {why}" for why in summary.get("incomplete") or ()]
    if claims.get("source"):
        lines.append(f"claims: {claims['source']}")
    for r in [head, *rows]:
        lines.append("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    return "\n".join(lines)

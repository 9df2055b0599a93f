"""The metrics table printed by `simulate` and `run`, next to the scenario's claims.

Each judged claim is an upper bound on the worse axis (or joint), measured over the last
``claims.window_s`` s (default 1 s): ``steady_state_error_pct`` (%), ``settling_time_s``
(s, ≤), ``chattering_pct`` (force p-p, % of the final F_d), ``stiffness_error_pct`` (K̂_e,
max over the window, % of ‖K_e‖), ``tracking_rms_pct`` and ``tracking_max_pct`` (F − F_d,
% of the reference's scale), ``effort_pp_Nm`` (N·m), ``effort_rate_max`` (N·m/s),
``environment_velocity_pp`` (ẋ_e p-p, m/s); of a unilateral contact (core/metrics.py
ContactStream): ``contact_overshoot_pct`` (the peak force after the first contact over
|F_d|, %), ``contact_bounces`` (≤), ``contact_settling_s`` (first contact to the 2 % band,
≤), ``impact_effort_max_Nm``, ``impact_effort_rate_max`` (N·m/s, over the impact's first
0.5 s), ``release_undershoot_pct`` (how far the force went below zero in the release,
% of |F_d|), ``contact_at_end`` (≤; 1 if the tool still touches the surface at the end, 0
if it left: a release claims 0). A stated claim the run has no value for (a
set-point metric of a moving reference, a metric of an axis that never settled) is not
met: a run is a success only if every claim it states was checked and held.
"""

from __future__ import annotations

from typing import Any

NOTES = ("source", "window_s", "D_k_final")  # core/scenario.py CLAIM_NOTES
AT_MOST = ("settling_time_s", "contact_bounces", "contact_settling_s",
           "contact_at_end")  # ≤, the others <


def _fmt(v: float | None, digits: int = 4) -> str:
    return "—" if v is None else f"{v:.{digits}g}"


def _worst(values: list[float | None]) -> float | None:
    return None if not values or any(v is None for v in values) else max(values)


def claim_values(summary: dict[str, Any]) -> dict[str, float | None]:
    """The measured value each claim key is judged on (the worse axis or joint)."""
    axes = summary["axes"]

    def ax(key: str) -> list[float | None]:
        return [a.get(key) for a in axes]

    def pct_of_desired(a: dict[str, Any]) -> float | None:
        c, d = a.get("chattering_pp_N"), a.get("desired_N")
        return None if c is None or not d else 100.0 * c / abs(d)

    env = summary.get("environment_oscillation") or []
    c = summary.get("contact") or {}
    return {
        "contact_overshoot_pct": c.get("overshoot_pct"),
        "contact_bounces": c.get("bounces"),
        "contact_settling_s": c.get("settling_s"),
        "impact_effort_max_Nm": c.get("effort_max_Nm"),
        "impact_effort_rate_max": c.get("effort_rate_max_Nm_per_s"),
        "release_undershoot_pct": c.get("release_undershoot_pct"),
        "contact_at_end": (None if c.get("touching_at_end") is None
                           else float(c["touching_at_end"])),
        "steady_state_error_pct": _worst(ax("steady_state_error_pct")),
        "settling_time_s": _worst(ax("settling_time_s")),
        "chattering_pct": _worst([pct_of_desired(a) for a in axes]),
        "stiffness_error_pct": summary.get("stiffness_error_max_pct",
                                           summary.get("stiffness_error_pct")),
        "tracking_rms_pct": _worst(ax("tracking_rms_pct")),
        "tracking_max_pct": _worst(ax("tracking_max_pct")),
        "effort_pp_Nm": _worst(list(summary.get("effort_pp_Nm") or [None])),
        "effort_rate_max": _worst(list(summary.get("effort_rate_max_Nm_per_s") or [None])),
        "environment_velocity_pp": _worst([e.get("velocity_pp_mps") for e in env] or [None]),
    }


def check_claims(summary: dict[str, Any], claims: dict[str, Any]) -> dict[str, bool | None]:
    """Per judged claim: True (held), False (not), None (no value to compare: not met)."""
    judged = [k for k in claims if k not in NOTES]
    if summary.get("incomplete"):  # data missing: nothing can be said to be met
        return dict.fromkeys(judged)
    if summary["diverged"]:
        return dict.fromkeys(judged, False)
    values = claim_values(summary)
    out: dict[str, bool | None] = {}
    for k in judged:
        v = values[k]
        out[k] = None if v is None else (v <= claims[k] if k in AT_MOST else v < claims[k])
    return out


def claims_met(summary: dict[str, Any], checks: dict[str, bool | None]) -> bool:
    """True if the run completed (no divergence, complete data) and every stated claim was
    checked and held."""
    if summary["diverged"] or summary.get("incomplete"):
        return False
    return all(v is True for v in checks.values())


def format_table(summary: dict[str, Any], claims: dict[str, Any] | None = None) -> str:
    """A plain-text table: one row per metric, columns x, y, claim, met."""
    claims = claims or {}
    checks = check_claims(summary, claims)
    ax = summary["axes"]
    rows: list[tuple[str, str, str, str, str]] = []

    def mark(key: str) -> str:
        if key not in checks:
            return ""
        unknown = "unverified" if summary.get("incomplete") else "NOT met (no value)"
        return {True: "met", False: "NOT met", None: unknown}[checks[key]]

    def bound(key: str, op: str = "<", unit: float = 1.0) -> str:
        return f"{op} {claims[key] * unit:g}" if key in claims else ""

    def row(label: str, x: float | None, y: float | None, key: str = "", op: str = "<",
            unit: float = 1.0, digits: int = 4) -> None:
        rows.append((label, _fmt(x, digits), _fmt(y, digits), bound(key, op, unit) if key
                     else "", mark(key) if key else ""))

    def both(key: str) -> tuple[float | None, float | None]:
        return ax[0].get(key), ax[1].get(key)

    def pct_of_desired(a: dict[str, Any]) -> float | None:
        c, d = a["chattering_pp_N"], a.get("desired_N")
        return None if c is None or not d else 100.0 * c / abs(d)

    row("steady-state error (%)", *both("steady_state_error_pct"), "steady_state_error_pct")
    row("2 % settling time (s)", *both("settling_time_s"), "settling_time_s", "<=")
    row("overshoot (%)", *both("overshoot_pct"))
    row("chattering p-p (N)", *both("chattering_pp_N"))
    row("chattering (% of F_d)", pct_of_desired(ax[0]), pct_of_desired(ax[1]), "chattering_pct")
    if any(a.get("tracking_rms_N") is not None for a in ax):
        row("tracking error RMS (N)", *both("tracking_rms_N"))
        row("tracking error RMS (% of scale)", *both("tracking_rms_pct"), "tracking_rms_pct")
        row("tracking error max (% of scale)", *both("tracking_max_pct"), "tracking_max_pct")
        row("  … max since first within 2 % (%)", *both("tracking_max_after_pct"))
        if any(a.get("lag_s") is not None for a in ax):
            row("lag of F behind F_d (ms)", *(None if v is None else 1e3 * v
                                               for v in both("lag_s")))
    env = summary.get("environment_oscillation")
    if env:
        mm = [None if e["velocity_pp_mps"] is None else 1e3 * e["velocity_pp_mps"] for e in env]
        row("env. velocity ẋ_e p-p (mm/s)", mm[0], mm[1], "environment_velocity_pp", "<", 1e3)
        row("env. oscillation (Hz)", env[0]["frequency_hz"], env[1]["frequency_hz"], digits=3)
    tau = summary.get("effort_pp_Nm")
    if tau:
        row("effort p-p, joints 1/2 (N·m)", tau[0], tau[1], "effort_pp_Nm")
    rate = summary.get("effort_rate_max_Nm_per_s")
    if rate:
        row("effort rate max, joints 1/2 (N·m/s)", rate[0], rate[1], "effort_rate_max")
    c = summary.get("contact")
    if c and c.get("first_contact_s") is not None:
        row("first contact (s)", c["first_contact_s"], None)
        row("peak force after contact (N)", c["peak_force_N"], None)
        row("  … over |F_d| (%)", c["overshoot_pct"], None, "contact_overshoot_pct")
        row("bounces after the first contact", c["bounces"], None, "contact_bounces", "<=")
        row("first contact → 2 % band (s)", c["settling_s"], None, "contact_settling_s", "<=")
        row("impact: effort max (N·m)", c["effort_max_Nm"], None, "impact_effort_max_Nm")
        row("impact: effort rate max (N·m/s)", c["effort_rate_max_Nm_per_s"], None,
            "impact_effort_rate_max")
        if c.get("release_undershoot_pct") is not None:
            row("release: force below 0 (% of F_d)", c["release_undershoot_pct"], None,
                "release_undershoot_pct")
        row("touching the surface at the end (1/0)", float(c["touching_at_end"]), None,
            "contact_at_end", "<=")
    K, D = summary.get("stiffness_estimate"), summary.get("uncertainty_bound")
    if summary.get("estimator_enabled") and K is not None:
        row("final K̂_e diagonal (N/m)", K[0][0], K[1][1], digits=7)
        if summary.get("stiffness_error_pct") is not None:
            row("K̂_e error, last (% of ‖K_e‖)", summary["stiffness_error_pct"], None)
        if summary.get("stiffness_error_max_pct") is not None or "stiffness_error_pct" in claims:
            rows.append(("K̂_e error, mean/max (%)", _fmt(summary.get("stiffness_error_mean_pct")),
                         _fmt(summary.get("stiffness_error_max_pct")),
                         f"max {bound('stiffness_error_pct')}" if "stiffness_error_pct" in claims
                         else "", mark("stiffness_error_pct")))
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
    window = summary.get("window_s", 1.0)
    lines.append(f"{summary['scenario']}: {summary['duration_s']:.4g} s of model time at "
                 f"{summary['control_rate_hz']:g} Hz, {status}"
                 + (f", wall {wall:.3g} s" if wall > 0 else "")
                 + f"; window: the last {window:g} s")
    lines += [f"incomplete: {why}" for why in summary.get("incomplete") or ()]
    if claims.get("source"):
        lines.append(f"claims: {claims['source']}")
    for r in [head, *rows]:
        lines.append("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    return "\n".join(lines)

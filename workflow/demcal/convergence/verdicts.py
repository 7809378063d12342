"""Convergence study: is a fidelity profile fine enough that refining it no longer moves the angle?

One knob of a base profile is refined at a time (``convergence.refine_by``: the factor the knob
is multiplied by), every variant runs the same seeds, and each refinement's shift of the mean
angle is judged against ``tolerance_deg`` with the seed-to-seed spread taken into account.
The seeds are common random numbers: seed s packs the same sample in the base and in a refined
variant (for dt, stiffness and lift speed exactly; for particle size the same random stream), so
the shift is estimated from the per-seed differences d_s = refined_s - base_s (a paired design):
shift = mean(d), SE = sd(d)/sqrt(n), 95 % interval = shift +- t(0.975, n-1) SE. With few seeds the
Student quantile (2.78 for 5 seeds) is wider than the normal 1.96, as it must be.

- converged: the 95 % interval of the shift lies inside +-tolerance;
- not converged: the interval lies entirely outside +-tolerance;
- undetermined: neither (the seed spread is too large for the number of seeds: add seeds).

A knob given a list of factors is a refinement ladder (:func:`ladder_table`): every level is also
judged against the finest, which says from which value on the knob is converged.

A profile is converged when every knob is. Pure data handling: the runs come from
``demcal repose --profile-set`` (workflow/rules/convergence.smk).
"""
from __future__ import annotations

import math

import pandas as pd
from scipy import stats

from demcal.convergence.ladders import BASE
from demcal.errors import UserError


def t95(n_pairs: int) -> float:
    """Two-sided 95 % Student quantile for the mean of n_pairs differences."""
    return float(stats.t.ppf(0.975, n_pairs - 1))


def paired_shift(refined: pd.DataFrame, base: pd.DataFrame) -> tuple[float, float, float]:
    """(shift, SE, half-width of the 95 % interval) from angles matched by seed."""
    d = (refined.set_index("seed").angle_deg - base.set_index("seed").angle_deg).to_numpy(float)
    if d.size < 2:
        return float(d.mean()), float("nan"), float("nan")
    se = float(d.std(ddof=1) / math.sqrt(d.size))
    return float(d.mean()), se, t95(d.size) * se


def seeds_to_decide(shift: float, sd_d: float, tolerance_deg: float, max_seeds: int = 1000) -> float:
    """Seeds a paired study would need for a verdict if the shift and the sd of the per-seed
    differences stayed as measured: the least n with t(0.975, n-1) sd_d / sqrt(n) below the
    distance of the shift from the tolerance. inf when the shift sits on the tolerance (or
    more than max_seeds would be needed): a planning figure for the next study, not a result.
    """
    margin = abs(abs(shift) - tolerance_deg)
    if not (math.isfinite(sd_d) and margin > 0):
        return math.inf
    for n in range(2, max_seeds + 1):
        if t95(n) * sd_d / math.sqrt(n) < margin:
            return float(n)
    return math.inf


def _shift_verdict(shift: float, half_width: float, tol: float) -> str:
    lo, hi = shift - half_width, shift + half_width
    if -tol <= lo and hi <= tol:
        return "converged"
    if lo > tol or hi < -tol:
        return "not converged"
    return "undetermined"


def convergence_table(runs: pd.DataFrame, tolerance_deg: float) -> pd.DataFrame:
    """One row per (profile, variant) from per-run rows.

    runs columns: profile, variant, knob_value, seed, angle_deg, n_particles, wall_time_s.
    Every variant must hold the same seeds as its base (paired design: the same seed packs
    the same way, so the shift is not blurred by a different set of seeds).
    """
    need = {"profile", "variant", "knob_value", "seed", "angle_deg", "n_particles", "wall_time_s"}
    if missing := need - set(runs.columns):
        raise UserError(f"convergence runs table lacks columns {sorted(missing)}")
    rows = []
    for profile, grp in runs.groupby("profile", sort=False):
        base = grp[grp.variant == BASE]
        if base.empty:
            raise UserError(f"convergence: profile {profile!r} has no base runs")
        base_seeds = sorted(base.seed)
        for variant, g in grp.groupby("variant", sort=False):
            if sorted(g.seed) != base_seeds:
                raise UserError(f"convergence: {profile}/{variant} ran seeds {sorted(g.seed)}, the base "
                                f"ran {base_seeds}; every variant needs the same seeds")
            a = g.angle_deg.to_numpy(float)
            row = {"profile": profile, "variant": variant,
                   "knob_value": g.knob_value.iloc[0], "n_seeds": a.size,
                   "n_particles_mean": float(g.n_particles.mean()),
                   "mean_angle_deg": float(a.mean()),
                   "sd_angle_deg": float(a.std(ddof=1)) if a.size > 1 else float("nan"),
                   "wall_time_s_mean": float(g.wall_time_s.mean())}
            if variant == BASE:
                row.update(shift_deg=0.0, shift_se_deg=0.0, shift_ci95_deg=0.0, verdict="",
                           seeds_to_decide=float("nan"))
            else:
                shift, se, half = paired_shift(g, base)
                row.update(shift_deg=shift, shift_se_deg=se, shift_ci95_deg=half,
                           verdict=_shift_verdict(shift, half, tolerance_deg) if math.isfinite(half)
                           else "undetermined",
                           seeds_to_decide=seeds_to_decide(shift, se * math.sqrt(a.size), tolerance_deg))
            rows.append(row)
    return pd.DataFrame(rows)


def profile_verdicts(table: pd.DataFrame) -> dict[str, str]:
    """converged only if every refinement is; not converged if any is; else undetermined."""
    out = {}
    for profile, g in table[table.variant != BASE].groupby("profile", sort=False):
        v = set(g.verdict)
        out[profile] = ("converged" if v == {"converged"} else
                        "not converged" if "not converged" in v else "undetermined")
    return out


def ladder_table(runs: pd.DataFrame, base_values: dict[str, dict], tolerance_deg: float) -> pd.DataFrame:
    """For each knob refined in two or more rungs: every level against the finest one tested.

    runs: as for :func:`convergence_table`, plus a column ``knob`` (the knob a variant refines;
    empty for the base). base_values: {profile: its settings} (the base level of each knob).
    Rows: profile, knob, level (0 = base), value, mean angle, shift = level minus finest (paired
    by seed), SE, 95 % half-width, verdict, and ``converged_from``: the coarsest value from which
    every finer level stays within tolerance of the finest (NaN if none), so a ladder answers
    "how fine must this knob be" rather than only "is the base fine enough".
    """
    if "knob" not in runs.columns:
        raise UserError("convergence runs table lacks the column 'knob'")
    rows = []
    for profile, grp in runs.groupby("profile", sort=False):
        base = grp[grp.variant == BASE]
        for knob, kg in grp[grp.variant != BASE].groupby("knob", sort=False):
            rungs = list(dict.fromkeys(kg.variant))       # config order: coarse to fine
            if len(rungs) < 2:
                continue
            levels = [(float(base_values[profile][knob]), base)] + \
                     [(float(kg[kg.variant == v].knob_value.iloc[0]), kg[kg.variant == v]) for v in rungs]
            finest = levels[-1][1]
            krows = []
            for i, (value, g) in enumerate(levels):
                shift, se, half = paired_shift(g, finest) if i < len(levels) - 1 else (0.0, 0.0, 0.0)
                verdict = ("" if i == len(levels) - 1 else
                           _shift_verdict(shift, half, tolerance_deg) if math.isfinite(half) else "undetermined")
                krows.append({"profile": profile, "knob": knob, "level": i, "value": value,
                              "n_seeds": len(g), "mean_angle_deg": float(g.angle_deg.mean()),
                              "sd_angle_deg": float(g.angle_deg.std(ddof=1)),
                              "shift_vs_finest_deg": shift, "shift_se_deg": se, "shift_ci95_deg": half,
                              "verdict": verdict, "finest": i == len(levels) - 1,
                              "wall_time_s_mean": float(g.wall_time_s.mean())})
            converged_from = float("nan")
            for r in reversed(krows[:-1]):
                if r["verdict"] != "converged":
                    break
                converged_from = r["value"]
            for r in krows:
                r["converged_from"] = converged_from
            rows += krows
    return pd.DataFrame(rows)


def ladder_markdown(ladders: pd.DataFrame, tolerance_deg: float) -> str:
    """The refinement ladders as a Markdown table (empty string if there are none)."""
    if ladders.empty:
        return ""
    lines = ["", f"Refinement ladders: each level against the finest level tested of the same knob "
             f"(paired by seed, tolerance {tolerance_deg:g} deg).", "",
             "| profile | knob | value | seeds | mean angle (deg) | sd (deg) | shift vs finest (deg) "
             "| 95 % interval (deg) | verdict | wall time per run (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in ladders.itertuples():
        finest = bool(r.finest)
        interval = "(finest)" if finest else \
            f"[{r.shift_vs_finest_deg - r.shift_ci95_deg:+.2f}, {r.shift_vs_finest_deg + r.shift_ci95_deg:+.2f}]"
        lines.append(f"| {r.profile} | {r.knob} | {r.value:g} | {r.n_seeds} | {r.mean_angle_deg:.2f} "
                     f"| {r.sd_angle_deg:.2f} | {'' if finest else f'{r.shift_vs_finest_deg:+.2f}'} "
                     f"| {interval} | {r.verdict} | {r.wall_time_s_mean:.0f} |")
    lines.append("")
    for (profile, knob), g in ladders.groupby(["profile", "knob"], sort=False):
        cf = g.converged_from.iloc[0]
        finest = g.value.iloc[-1]
        lines.append(f"- {profile}, {knob}: " + (f"converged from {cf:g} (within {tolerance_deg:g} deg of {finest:g})"
                                                 if math.isfinite(cf) else
                                                 f"no level shown within {tolerance_deg:g} deg of {finest:g}"))
    return "\n".join(lines) + "\n"


def _interval(r) -> str:
    if r.variant == BASE or not math.isfinite(r.shift_ci95_deg):
        return ""
    return f"[{r.shift_deg - r.shift_ci95_deg:+.2f}, {r.shift_deg + r.shift_ci95_deg:+.2f}]"


def _seeds(r) -> str:
    if r.variant == BASE or r.verdict != "undetermined":
        return ""
    return f"~{r.seeds_to_decide:.0f}" if math.isfinite(r.seeds_to_decide) else "> 1000"


def to_markdown(table: pd.DataFrame, verdicts: dict[str, str], tolerance_deg: float) -> str:
    lines = [f"Tolerance on the mean angle: {tolerance_deg:g} deg; shift = refined minus base mean, "
             "paired by seed: SE = sd of the per-seed differences / sqrt(seeds), 95 % interval = "
             "shift +- t(0.975, seeds-1) SE. Seeds to decide: how many seeds an undetermined "
             "verdict would need if its shift and spread stayed as measured (planning only).", "",
             "| profile | variant (refined knob = value) | seeds | particles | mean angle (deg) | sd (deg) "
             "| shift (deg) | SE (deg) | 95 % interval (deg) | verdict | seeds to decide | wall time per run (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        name = "base" if r.variant == BASE else f"{r.variant} = {r.knob_value:g}"
        lines.append(f"| {r.profile} | {name} | {r.n_seeds} | {r.n_particles_mean:.0f} | {r.mean_angle_deg:.2f} "
                     f"| {r.sd_angle_deg:.2f} | {r.shift_deg:+.2f} | {r.shift_se_deg:.2f} "
                     f"| {_interval(r)} | {r.verdict} | {_seeds(r)} "
                     f"| {r.wall_time_s_mean:.0f} |")
    lines.append("")
    lines += [f"- profile **{p}**: {v}" for p, v in verdicts.items()]
    return "\n".join(lines) + "\n"

"""Can the response-surface box reach the target? Asked of the screening runs, before the
Box-Behnken design is spent (results/pb/target_reach.json).

The screen's first-order model (intercept = mean of the runs, coded effects b_i) predicts the
response over the response-surface box with every other factor at its baseline: each response-
surface factor contributes b_i c over its range c in the screen's coded units (extrapolated where
the box is wider than the screen's range), the others b_i c(baseline). The target is called
unreachable when it lies outside both that predicted range and the range the screening runs
themselves gave, each widened by its own noise margin: t(0.975, df) x the standard error of the
model's prediction at the box's extreme corner (sigma sqrt((1 + sum c_i^2) / N) for orthogonal
+-1 columns) for the model's range, t(0.975, df) x sigma for a single run's. sigma is the runs'
residual SD when the dummy columns leave at least 3 df, else Lenth's (1989) pseudo standard error
of the effects x sqrt(N) on m/3 df (a PB-8 on 6 factors has 1 residual df, and t(0.975, 1) = 12.7
would let the margin swallow any target). A first-order model sees no curvature
or interaction, so the check only stops a study whose target is far outside what the screen saw;
`screening.check_target: false` runs the design anyway.
"""
from __future__ import annotations

import math

import pandas as pd
from scipy import stats

from demcal.stats import screening

# fewer residual df than this and the dummy columns' SD is too uncertain to bound anything
MIN_RESIDUAL_DF = 3

# profile knobs that limit what a repose test can show, and what they do
LIMITING_KNOBS = {
    "lift_speed_factor": "times the lab's lift speed: a fast lift makes the column collapse flat",
    "geometry_scale": "times the cylinder and fill: with few particle diameters there is no heap to measure",
    "stiffness_reduction": "times softer particles than the material: moves the angle by tens of degrees",
    "particle_scale": "times the particle size",
}


def _coded(value, low, high):
    return (float(value) - (low + high) / 2) / ((high - low) / 2)


def baseline_value(cfg, factor: str) -> float:
    """A factor's value when a stage does not vary it: its pair property in contact.pairs."""
    f = cfg["factors"][factor]
    return float(cfg["contact"]["pairs"][f["pair"]][f["parameter"]])


def screen_reach(cfg, runs: pd.DataFrame, pb_factors: pd.DataFrame, rs_names, target: float,
                 response: str, profile: str) -> dict:
    """The check's numbers and verdict (module docstring). `runs`: the screen's run table."""
    names = list(pb_factors["factor"])
    rs_names = list(rs_names)
    out = {"target_deg": float(target), "response_surface_factors": rs_names, "screened_factors": names,
           "profile": profile}
    covered = [n for n in rs_names if n in names]
    if not covered:
        return {**out, "checked": False, "reachable": None,
                "reason": "no response-surface factor was screened: the screen says nothing about that box"}
    sc = screening.analyse_screening(runs, names, response)
    b = sc.table.set_index("factor")["effect"]
    pf = pb_factors.set_index("factor")
    ranges = cfg["response_surface"].get("ranges") or {}
    lo = hi = sc.mean
    leverage = 1.0  # 1 + sum of squared coded positions at the extreme corner: var(prediction) / (sigma^2 / N)
    for n in names:
        low, high = float(pf.loc[n, "low"]), float(pf.loc[n, "high"])
        if n in rs_names:
            r = ranges.get(n, cfg["factors"][n])
            c = [_coded(r["low"], low, high), _coded(r["high"], low, high)]
            ends = [b[n] * c[0], b[n] * c[1]]
            lo, hi = lo + min(ends), hi + max(ends)
            leverage += max(c[0] ** 2, c[1] ** 2)
        else:
            c = _coded(baseline_value(cfg, n), low, high)
            lo, hi = lo + b[n] * c, hi + b[n] * c
            leverage += c ** 2
    y = runs[response].astype(float)
    if sc.residual_df >= MIN_RESIDUAL_DF:
        sd, df, source = math.sqrt(sc.residual_ss / sc.residual_df), sc.residual_df, "residual"
    else:  # 1-2 dummy columns say almost nothing about sigma (t(0.975, 1) = 12.7): Lenth's PSE instead
        sd, df, source = screening.lenth_pse(b.to_numpy()) * math.sqrt(sc.n_runs), len(names) / 3.0, "lenth"
    t = float(stats.t.ppf(0.975, df))
    model_margin, run_margin = t * sd * math.sqrt(leverage / sc.n_runs), t * sd
    low_end = min(lo - model_margin, float(y.min()) - run_margin)
    high_end = max(hi + model_margin, float(y.max()) + run_margin)
    reachable = low_end <= target <= high_end
    out.update({"checked": True, "reachable": bool(reachable),
                "observed_deg": [float(y.min()), float(y.max())], "model_deg": [float(lo), float(hi)],
                "noise_margin_deg": {"model": model_margin, "run": run_margin},
                "sigma_deg": sd, "sigma_from": source, "sigma_df": df,
                "reach_deg": [float(low_end), float(high_end)],
                "unscreened_response_surface_factors": [n for n in rs_names if n not in names]})
    out["reason"] = ("the target lies inside what the screen reached" if reachable else
                     unreachable_message(out, cfg, profile))
    return out


def unreachable_message(r: dict, cfg, profile: str) -> str:
    side = "above" if r["target_deg"] > r["reach_deg"][1] else "below"
    knobs = cfg["profiles"].get(profile, {})
    limits = [f"{k} {knobs[k]:g} ({why})" for k, why in LIMITING_KNOBS.items() if k in knobs and float(knobs[k]) != 1]
    return (f"target {r['target_deg']:g} deg lies {side} everything the screen reached: its runs gave "
            f"{r['observed_deg'][0]:.1f}-{r['observed_deg'][1]:.1f} deg and its first-order model "
            f"{r['model_deg'][0]:.1f}-{r['model_deg'][1]:.1f} deg over the response-surface box "
            f"({', '.join(r['response_surface_factors'])}); with noise it reaches "
            + (f"at most {r['reach_deg'][1]:.1f} deg. " if side == "above" else f"at least {r['reach_deg'][0]:.1f} deg. ")
            + f"The box cannot calibrate to it at profile '{profile}'"
            + (f", whose settings limit the pile: {'; '.join(limits)}" if limits else "")
            + ". Widen the ranges (factors, response_surface.ranges) towards the target, or change the profile "
              f"(profiles.{profile}); screening.check_target: false runs the design anyway")

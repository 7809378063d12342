"""The one final answer of a calibration (results/calibrated/calibration.json) and its rounds table."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from demcal.calibrate.refine import CALIBRATED, t95

# the paper's own verification: simulated 37.63 deg against the measured 37.36 (0.71 %)
PAPER_VERIFIED_DEG, PAPER_ERROR_PERCENT = 37.63, 0.71


def _interval(angles):
    a = np.asarray(angles, dtype=float)
    n = len(a)
    mean = float(a.mean())
    hw = t95(n) * float(a.std(ddof=1)) / math.sqrt(n) if n > 1 else math.inf
    return mean, hw


def _answer(final: dict, last, target: float) -> dict:
    """The interval that decided, or (not calibrated) the one the stopping reason quotes: the last
    round's own seeds; or, with the pooled-line rule, the line through every refine run read at
    the last round's setting, or every run made at that setting over several rounds. The round's
    own mean stays beside it."""
    own = {"mean_deg": float(last["mean_deg"]), "ci95_deg": [float(last["ci95_low_deg"]), float(last["ci95_high_deg"])],
           "n_seeds": int(last["seeds"])}
    iv = final.get("interval")
    if iv and (iv.get("settings", 1) > 1 or int(iv["runs"]) > int(last["seeds"])):
        m, hw = float(iv["mean_deg"]), float(iv["half_width_deg"])
        if iv.get("settings", 1) > 1:
            source = (f"a line through {int(iv['runs'])} refine runs at {int(iv['settings'])} settings "
                      "(calibration.rule: pooled_line), read at the final setting")
        else:
            source = (f"all {int(iv['runs'])} refine runs at the final setting, over several rounds "
                      "(calibration.rule: pooled_line)")
        # n_seeds: runs at the final setting (for the line, the last round's; its other runs are elsewhere)
        n_here = int(last["seeds"]) if iv.get("settings", 1) > 1 else int(iv["runs"])
        out = {"mean_deg": m, "ci95_deg": [m - hw, m + hw], "n_seeds": n_here, "from": source,
               "own_seeds": own}
    else:
        out = own
    out["relative_error_percent"] = 100 * abs(out["mean_deg"] - target) / target
    return out


def calibration_summary(final: dict, rows: list[dict], factors: pd.DataFrame, target: float, tolerance: float,
                        n_runs: int, run_seconds: float, profile: str, refine_runs: int) -> tuple[dict, pd.DataFrame]:
    """(calibration.json, rounds table). `final` is the stopping decision; `rows` one per round with
    its position, point, seeds, angles and levels."""
    names = list(factors["factor"])
    table = []
    for r in rows:
        mean, hw = _interval(r["angles"])
        table.append({"round": r["round"], "position": r["position"], "seeds": r["seeds"], "mean_deg": mean,
                      "ci95_low_deg": mean - hw, "ci95_high_deg": mean + hw,
                      "inside": abs(mean - target) + hw <= tolerance, **{n: r[n] for n in names}})
    table = pd.DataFrame(table)
    last = table.iloc[-1] if len(table) else None
    f = factors.set_index("factor")
    status = "calibrated" if final["action"] == CALIBRATED else "not_calibrated"
    levels = {n: float(last[n]) for n in names} if last is not None else {}
    summary = {
        "status": status,
        "reason": final["reason"],
        "parameters": {n: {"value": levels[n], "unit": f.loc[n, "unit"] or "-", "parameter": f.loc[n, "parameter"],
                           "pair": f.loc[n, "pair"]} for n in levels},
        "target_deg": target,
        "tolerance_deg": tolerance,
        ("verified" if status == "calibrated" else "last_round"): None if last is None else _answer(final, last, target),
        "rounds": int(len(table)),
        "refine_runs": int(refine_runs),
        "dem_runs": int(n_runs),
        "run_seconds": float(run_seconds),
        "profile": profile,
        "paper": {"verified_deg": PAPER_VERIFIED_DEG, "relative_error_percent": PAPER_ERROR_PERCENT},
    }
    return summary, table

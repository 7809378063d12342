"""results/bending/summary.json: the bending verification at the calibrated optimum over seeds.

Per seed the bending strength (peak of the smoothed stress curve) and, when a measured curve is
given, R2 of its curve (`demcal.bending_compare`); over the seeds the mean and SD of the strength,
the relative error of the mean against the measured peak, and R2 of the mean curve (the seeds'
stress averaged pointwise on the displacement range every seed covers).
"""
from __future__ import annotations

import numpy as np

from demcal.bending.compare import clean_curve, compare_curves, peak_error

NO_CURVE_REASON = ("no measured curve: bending_test.measured_curve_csv is null, so only the peak is "
                   "compared (the reference paper prints the measured peak, not the curve)")


def mean_curve(curves, n=200):
    """(grid, mean stress) of [(displacement, stress), ...] over the range all curves cover."""
    cleaned = [clean_curve(d, s) for d, s in curves]
    lo = max(d[0] for d, _ in cleaned)
    hi = min(d[-1] for d, _ in cleaned)
    if not hi > lo:
        raise ValueError("the seeds' bending curves share no displacement range")
    x = np.linspace(lo, hi, int(n))
    return x, np.mean([np.interp(x, d, s) for d, s in cleaned], axis=0)


def _r2_or_reason(d, s, measured):
    try:
        return compare_curves(d, s, *measured).r2, None
    except ValueError as exc:  # e.g. no displacement overlap: say so instead of failing the study
        return None, str(exc)


def summarize(runs: list[dict], measured_peak_Pa, paper_simulated_Pa=None, measured_curve=None,
              profile=None) -> dict:
    """runs: [{seed, bending_strength_Pa, peak_displacement_m, curve: (displacement_m, stress_Pa)}]."""
    strengths = np.array([float(r["bending_strength_Pa"]) for r in runs])
    mean = float(strengths.mean())
    per_seed = []
    for r in runs:
        row = {"seed": int(r["seed"]), "bending_strength_Pa": float(r["bending_strength_Pa"]),
               "peak_displacement_m": float(r["peak_displacement_m"]), "r2": None}
        if measured_peak_Pa is not None:
            row["relative_error_percent"] = 100.0 * abs(peak_error(row["bending_strength_Pa"], measured_peak_Pa))
        per_seed.append(row)
    out = {
        "profile": profile,
        "seeds": [int(r["seed"]) for r in runs],
        "n_repeats": len(runs),
        "strengths_Pa": [float(x) for x in strengths],
        "mean_strength_Pa": mean,
        "sd_strength_Pa": float(strengths.std(ddof=1)) if len(runs) > 1 else None,
        "measured_strength_Pa": None if measured_peak_Pa is None else float(measured_peak_Pa),
        "relative_error_percent": None,
        "signed_error_percent": None,
        "paper_simulated_strength_Pa": None if paper_simulated_Pa is None else float(paper_simulated_Pa),
        "runs": per_seed,
        "r2_per_seed": None,
        "r2_mean_curve": None,
        "r2_reason": NO_CURVE_REASON,
    }
    if measured_peak_Pa is not None:
        e = peak_error(mean, measured_peak_Pa)
        out["relative_error_percent"] = 100.0 * abs(e)  # as the paper's 1.39 % and verify/summary.json
        out["signed_error_percent"] = 100.0 * e
    if measured_curve is not None:
        reasons = []
        for row, r in zip(per_seed, runs):
            row["r2"], why = _r2_or_reason(*r["curve"], measured_curve)
            if why:
                reasons.append(f"seed {row['seed']}: {why}")
        out["r2_per_seed"] = {str(row["seed"]): row["r2"] for row in per_seed}
        try:
            out["r2_mean_curve"], why = _r2_or_reason(*mean_curve([r["curve"] for r in runs]), measured_curve)
        except ValueError as exc:
            why = str(exc)
        if why:
            reasons.append(f"mean curve: {why}")
        out["r2_reason"] = "; ".join(reasons) or None
    return out

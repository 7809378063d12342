"""The verification summary: the simulated angles at the chosen optimum against the target."""
from __future__ import annotations

import math

import numpy as np


def verification_summary(calibrated: dict, predicted: float, target: float, angles: list[float],
                         seeds: list[int], measure: str) -> dict:
    a = np.asarray(angles, dtype=float)
    mean = float(a.mean())
    sd = float(a.std(ddof=1)) if len(a) > 1 else float("nan")
    return {
        "calibrated": {k: float(v) for k, v in calibrated.items()},
        "target_deg": float(target),
        "predicted_deg": float(predicted),
        "simulated_mean_deg": mean,
        "simulated_sd_deg": sd if math.isfinite(sd) else None,
        "relative_error_percent": 100.0 * abs(mean - target) / target,
        "n_repeats": int(len(a)),
        "seeds": [int(s) for s in seeds],
        "angles_deg": [float(x) for x in a],
        "measure": measure,
    }

"""Standardised residual of one segment statistic: recorded mean minus simulated mean, against
the noise of both (simulation seeds and recorded replicates), never a guessed constant.

Reference distribution (normal errors, independent seeds and replicates):
- k >= 2 recorded replicates: Welch's t, se^2 = s_sim^2/m + s_rec^2/k, Welch-Satterthwaite df.
  Welch, not the pooled t, because seed scatter and lab scatter have different causes and need
  not be equal.
- one recorded value, or a printed mean of n repeats without its spread: the recorded scatter is
  unknown, so the seed scatter stands in for it: se^2 = s_sim^2 (1/m + 1/n), t with m - 1 df
  (a prediction-interval test). The result says so in `noise`.
The t reference (not a normal one) matters: with 3-5 seeds the variance estimate is itself noisy
and a z-test would flag pure noise far more often than its nominal level.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from demcal.errors import UserError


@dataclass(frozen=True)
class Residual:
    difference: float  # recorded mean - simulated mean, in the segment's unit
    se: float
    statistic: float  # difference / se
    df: float
    p_value: float  # two-sided
    noise: str  # plain words: where the noise came from


def standardised_residual(sim, rec, *, rec_n: int | None = None) -> Residual:
    """sim: one value per seed (>= 2). rec: one value per recorded replicate, or a single recorded
    mean with rec_n repeats behind it whose spread is unknown (rec_n None: counted as one)."""
    sim = np.asarray(sim, dtype=float)
    rec = np.asarray(rec, dtype=float)
    if sim.size < 2:
        raise UserError(f"{sim.size} simulation seed(s): the seed noise needs at least 2")
    if rec.size < 1:
        raise UserError("no recorded value to compare with")
    m, k = sim.size, rec.size
    diff = float(rec.mean() - sim.mean())
    s2_sim = float(sim.var(ddof=1))
    if k >= 2:
        s2_rec = float(rec.var(ddof=1))
        a, b = s2_sim / m, s2_rec / k
        se2 = a + b
        df = se2**2 / (a**2 / (m - 1) + b**2 / (k - 1)) if se2 > 0 else float(m + k - 2)
        noise = f"{m} seeds and {k} recorded replicates (Welch)"
    else:
        n = rec_n or 1
        se2 = s2_sim * (1.0 / m + 1.0 / n)
        df = float(m - 1)
        noise = (f"seed noise only ({m} seeds): one recorded value" if n == 1 else
                 f"seed noise only ({m} seeds): recorded mean of {n} repeats, their spread not given")
    se = math.sqrt(se2)
    if se == 0:
        # no scatter anywhere: any difference is beyond the noise, none is within it
        stat = 0.0 if diff == 0 else math.copysign(math.inf, diff)
        return Residual(diff, 0.0, stat, df, 1.0 if diff == 0 else 0.0, noise + "; zero scatter")
    stat = diff / se
    return Residual(diff, se, stat, df, float(2.0 * stats.t.sf(abs(stat), df)), noise)

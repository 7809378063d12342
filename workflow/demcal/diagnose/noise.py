"""Standardised residual of one segment statistic: recorded mean minus simulated mean, against
the noise of both (simulation seeds and recorded replicates), never a guessed constant.

Reference distribution (normal errors, independent seeds and replicates):
- k >= 2 recorded replicates: Welch's t, se^2 = s_sim^2/m + s_rec^2/k, Welch-Satterthwaite df.
  Welch, not the pooled t, because seed scatter and lab scatter have different causes and need
  not be equal.
- one recorded value, or a printed mean of n repeats without its spread: the recorded scatter is
  unknown, so the seed scatter stands in for it: se^2 = s_sim^2 (1/m + 1/n), t with m - 1 df
  (a prediction-interval test). The result says so in `noise`.
A quantised value (a position read off sampled points: its resolution is the sampling step q)
has the error of each side's mean floored at q^2 / 12, the variance of a uniform rounding error,
not divided by the replicates: replicates read off one sampling grid land on the same sample
and share their rounding, so they agree exactly and their spread says nothing about it. Without
the floor a difference of one step scores infinitely many standard errors (found 2026-12-21 on a
springback, docs/diagnosis.md).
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


def standardised_residual(sim, rec, *, rec_n: int | None = None, sim_step: float = 0.0,
                          rec_step: float = 0.0) -> Residual:
    """sim: one value per seed (>= 2). rec: one value per recorded replicate, or a single recorded
    mean with rec_n repeats behind it whose spread is unknown (rec_n None: counted as one).
    sim_step, rec_step: each side's resolution (sampling step; 0 = continuous values)."""
    sim = np.asarray(sim, dtype=float)
    rec = np.asarray(rec, dtype=float)
    if sim.size < 2:
        raise UserError(f"{sim.size} simulation seed(s): the seed noise needs at least 2")
    if rec.size < 1:
        raise UserError("no recorded value to compare with")
    m, k = sim.size, rec.size
    diff = float(rec.mean() - sim.mean())
    # each side's mean: its spread over the replicates, or its rounding where that is larger
    # (replicates read off one sampling grid share their rounding, so it does not average out)
    floor_sim, floor_rec = sim_step**2 / 12.0, rec_step**2 / 12.0
    v_sim = float(sim.var(ddof=1))
    if k >= 2:
        v_rec, n_rec = float(rec.var(ddof=1)), k
        noise = f"{m} seeds and {k} recorded replicates (Welch)"
    else:  # one recorded value, or a mean whose spread is not given: the seed scatter stands in
        v_rec, n_rec = max(v_sim, floor_sim), rec_n or 1  # the seed scatter, at least its resolution
        noise = (f"seed noise only ({m} seeds): one recorded value" if n_rec == 1 else
                 f"seed noise only ({m} seeds): recorded mean of {n_rec} repeats, their spread not given")
    a, b = max(v_sim / m, floor_sim), max(v_rec / n_rec, floor_rec)
    se2 = a + b
    if k >= 2:
        # Welch-Satterthwaite; a floored side is counted as if estimated on its n - 1 df
        # (conservative: a known floor would add nothing to the denominator)
        df = se2**2 / (a**2 / (m - 1) + b**2 / (k - 1)) if se2 > 0 else float(m + k - 2)
    else:
        df = float(m - 1)
    floored = [side for side, v, fl in (("simulated", a, v_sim / m), ("recorded", b, v_rec / n_rec)) if v > fl]
    if floored:
        noise += f"; {' and '.join(floored)} mean's error floored at its sampling resolution (step^2/12)"
    se = math.sqrt(se2)
    if se == 0:
        # no scatter anywhere: any difference is beyond the noise, none is within it
        stat = 0.0 if diff == 0 else math.copysign(math.inf, diff)
        return Residual(diff, 0.0, stat, df, 1.0 if diff == 0 else 0.0, noise + "; zero scatter")
    stat = diff / se
    return Residual(diff, se, stat, df, float(2.0 * stats.t.sf(abs(stat), df)), noise)

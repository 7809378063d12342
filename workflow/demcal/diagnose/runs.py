"""Wald-Wolfowitz runs test for sign clustering of the residuals along a curve or profile.

A segment can match on average and still be misshapen (too high at one end, too low at the other):
then the residual signs come in long runs. The test is the exact conditional one (given the
numbers of + and - signs, every arrangement equally likely), one-sided for too FEW runs.
statsmodels.sandbox.stats.runs.runstest_1samp offers only the normal approximation, which is
poor at the 6-20 points a segment has, so the exact distribution is written out here.

Neighbouring points of a smooth curve share their noise, so their signs cluster even without a
misfit. The points are therefore thinned to a step at which the seed-to-seed deviations have lost
their correlation (lag-autocorrelation below MAX_AUTOCORR), estimated from the seeds (and the
recorded replicates) themselves.
"""
from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

MAX_AUTOCORR = 0.15  # signs of residuals this weakly correlated behave as independent for the test
MIN_RUN_POINTS = 4  # fewer points cannot show a cluster


@dataclass(frozen=True)
class RunsResult:
    runs: int
    expected: float
    n_points: int
    step: int  # every step-th grid point was used
    p_value: float  # one-sided: this few runs or fewer


def _prob_runs(r: int, n1: int, n2: int) -> float:
    """P(R = r) for n1 pluses and n2 minuses in random order."""
    total = comb(n1 + n2, n1)
    if r % 2 == 0:
        k = r // 2
        return 2 * comb(n1 - 1, k - 1) * comb(n2 - 1, k - 1) / total
    k = (r - 1) // 2
    return (comb(n1 - 1, k) * comb(n2 - 1, k - 1) + comb(n1 - 1, k - 1) * comb(n2 - 1, k)) / total


def runs_test(residuals) -> RunsResult:
    """Exact one-sided runs test on the signs of residuals (zeros dropped)."""
    x = np.asarray(residuals, dtype=float)
    signs = np.sign(x[np.isfinite(x) & (x != 0)])
    n1, n2 = int((signs > 0).sum()), int((signs < 0).sum())
    n = n1 + n2
    if n1 == 0 or n2 == 0:
        # all one sign: the conditional test has nothing to test (the residual test carries a bias)
        return RunsResult(1 if n else 0, 1.0 if n else 0.0, n, 1, 1.0)
    runs = 1 + int((signs[1:] != signs[:-1]).sum())
    p = sum(_prob_runs(r, n1, n2) for r in range(2, runs + 1))
    return RunsResult(runs, 1.0 + 2.0 * n1 * n2 / n, n, 1, float(min(1.0, p)))


def decorrelation_step(deviations: np.ndarray) -> int:
    """Smallest grid step at which the pooled lag-autocorrelation of deviations (rows: seeds or
    replicates minus their mean, columns: grid points) falls below MAX_AUTOCORR."""
    d = np.asarray(deviations, dtype=float)
    d = d[:, np.isfinite(d).all(axis=0)]
    p = d.shape[1]
    var = float((d * d).mean())
    if p < 2 or var == 0:
        return 1
    for lag in range(1, p // MIN_RUN_POINTS + 1):
        if float((d[:, lag:] * d[:, :-lag]).mean()) / var < MAX_AUTOCORR:
            return lag
    return max(1, p // MIN_RUN_POINTS)


def thinned_runs_test(sim_curves: np.ndarray, rec_curves: np.ndarray) -> RunsResult:
    """Runs test of (recorded mean - simulated mean) along the grid, thinned to independence."""
    sim = np.atleast_2d(np.asarray(sim_curves, dtype=float))
    rec = np.atleast_2d(np.asarray(rec_curves, dtype=float))
    devs = [sim - sim.mean(axis=0)]
    if rec.shape[0] >= 2:
        devs.append(rec - rec.mean(axis=0))
    step = decorrelation_step(np.vstack(devs))
    resid = (rec.mean(axis=0) - sim.mean(axis=0))[::step]
    res = runs_test(resid)
    return RunsResult(res.runs, res.expected, res.n_points, step, res.p_value)

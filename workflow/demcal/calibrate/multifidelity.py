"""Two-level autoregressive co-kriging (Kennedy & O'Hagan 2000, in Le Gratiet's recursive form 2014):

    y_hi(x) = rho * y_lo(x) + delta(x)

with y_lo a GP fitted to many cheap runs (e.g. lift factor 100) and delta a second GP fitted to
the few expensive runs' departures from rho * (the cheap GP's mean at their settings). Each level
is an `Emulator`, so each has its seed noise from its own replicates. rho is the least-squares
slope of the expensive runs on the cheap GP's mean at their settings (with an intercept).

Prediction: mean rho mu_lo(x) + mu_delta(x), variance rho^2 s_lo(x)^2 + s_delta(x)^2 (the recursive
approximation: the cheap GP's uncertainty at the expensive settings is not carried into delta's
fit, which is exact when the cheap runs include those settings and are many).

It has the `Emulator` interface the sequential search uses (predict, gradient, replicates and
noise of the expensive level, with_believed), so `sequential.assess`/`propose` and
`posterior.Response` take it in place of a single-fidelity emulator.
"""
from __future__ import annotations

import numpy as np

import copy

from demcal.calibrate.emulator import Emulator, check_runs, mean_gradient
from demcal.errors import UserError


class CoKriging:
    def __init__(self, seed: int = 0, n_restarts: int = 2, rho_bounds: tuple[float, float] = (-3.0, 3.0)):
        self.seed, self.n_restarts, self.rho_bounds = seed, n_restarts, rho_bounds

    def fit(self, X_lo, y_lo, X_hi, y_hi) -> "CoKriging":
        X_lo, y_lo = check_runs(X_lo, y_lo, "cheap runs")
        X_hi, y_hi = check_runs(X_hi, y_hi, "expensive runs")
        if X_lo.shape[1] != X_hi.shape[1]:
            raise UserError(f"expensive runs: {X_hi.shape[1]} factors, the cheap runs have {X_lo.shape[1]}")
        self.low = Emulator(self.n_restarts, self.seed).fit(X_lo, y_lo)
        mu_lo_hi = self.low.predict(X_hi)[0]
        # rho: least squares of the expensive runs on the cheap GP's mean at their settings, with an
        # intercept (the offset then goes to delta). With 8-16 expensive settings at a seed sd of 6
        # deg it scatters widely (0.2-2.2 for a true 1.25 on synthetic draws), as did a search on
        # delta's marginal likelihood tried first; its uncertainty is not carried into predict's sd
        A = np.column_stack([mu_lo_hi, np.ones_like(mu_lo_hi)])
        self.rho = float(np.clip(np.linalg.lstsq(A, y_hi, rcond=None)[0][0], *self.rho_bounds))
        self.delta = Emulator(self.n_restarts, self.seed).fit(X_hi, y_hi - self.rho * mu_lo_hi)
        return self

    @property
    def noise_variance(self) -> float:
        """The expensive level's seed noise (what a verification at that fidelity sees)."""
        return self.delta.noise_variance

    def predict(self, X) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Expensive-fidelity mean response, sd of that mean, sd of one expensive run."""
        m_lo, s_lo, _ = self.low.predict(X)
        m_d, s_d, _ = self.delta.predict(X)
        sd_mean = np.sqrt(self.rho ** 2 * s_lo ** 2 + s_d ** 2)
        return self.rho * m_lo + m_d, sd_mean, np.sqrt(sd_mean ** 2 + self.noise_variance)

    @property
    def noise_sd(self) -> float:
        return float(np.sqrt(self.noise_variance))

    @property
    def replicates(self):
        """The expensive runs' settings, means, counts and noise d.f. (what a stop rule counts)."""
        return self.delta.replicates

    def gradient(self, x, step: float = 1e-4) -> np.ndarray:
        """d(expensive mean)/dx at one coded setting, by central differences."""
        return mean_gradient(self, x, step)

    def with_believed(self, X_extra, y_extra) -> "CoKriging":
        """Pretend expensive runs (the kriging believer inside a batch): they go to delta, as the
        departure of the pretended value from rho x the cheap mean there."""
        X_extra = np.atleast_2d(X_extra)
        clone = copy.copy(self)
        clone.delta = self.delta.with_believed(X_extra, np.ravel(y_extra) - self.rho * self.low.predict(X_extra)[0])
        return clone


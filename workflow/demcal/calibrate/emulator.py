"""A Gaussian-process emulator of one scalar DEM response (e.g. the angle of repose, deg) over the
coded factors in [-1, 1]^d.

The seed-to-seed noise is *measured*, not learned: runs at the same setting with different seeds
give a pooled within-setting variance s^2 (on sum(n_i - 1) degrees of freedom), and the GP is fitted
to the setting means with per-point noise s^2 / n_i (scikit-learn's `alpha`). A free WhiteKernel
would trade noise against signal in the likelihood and, with a few dozen runs, is often fitted to
~0 or to all the variance; replicates pin it. The GP itself is scikit-learn's
GaussianProcessRegressor with a constant x anisotropic Matern 5/2 kernel (one length scale per
factor: an inert factor gets a long one).

`predict` gives the mean response and two sds: of the mean response (what a verification estimates
with many seeds) and of one new run (that plus the seed noise).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import ConstantKernel, Matern
from threadpoolctl import threadpool_limits

from demcal.errors import UserError

# setting keys: coded levels rounded so that float noise from JSON round trips cannot split a setting
_KEY_DECIMALS = 9
# prior variance of the constant mean, in units of the spread of the setting means
BIAS_VARIANCE = 10.0


def one_blas_thread():
    """The GP's matrices are tens of rows: threaded BLAS only adds overhead, and on cores busy with
    DEM runs it made a fit ~7x slower (measured 2026-12-16: 4.7 s vs 0.64 s for one test loop)."""
    return threadpool_limits(limits=1)


@dataclass(frozen=True)
class Replicates:
    """Runs grouped by setting."""
    settings: np.ndarray      # (m, d) distinct coded settings, in first-seen order
    means: np.ndarray         # (m,) mean response per setting
    counts: np.ndarray        # (m,) runs per setting
    noise_variance: float     # pooled within-setting variance (nan when no setting has 2 runs)
    noise_df: int             # its degrees of freedom: sum(n_i - 1)


def check_runs(X, y, field: str = "runs") -> tuple[np.ndarray, np.ndarray]:
    X = np.atleast_2d(np.asarray(X, dtype=float))
    y = np.asarray(y, dtype=float).ravel()
    if X.shape[0] != y.shape[0]:
        raise UserError(f"{field}: {X.shape[0]} settings but {y.shape[0]} responses")
    if X.shape[0] == 0:
        raise UserError(f"{field}: no runs")
    if not np.all(np.isfinite(y)):
        bad = int(np.flatnonzero(~np.isfinite(y))[0])
        raise UserError(f"{field}: response of run {bad} is {y[bad]} (a failed run must be left out, not passed as NaN)")
    if not np.all(np.isfinite(X)):
        raise UserError(f"{field}: a setting is not finite")
    return X, y


def group_replicates(X, y) -> Replicates:
    """Group runs by setting and pool the within-setting variance (the seed noise)."""
    X, y = check_runs(X, y)
    keys: dict[tuple, int] = {}
    groups: list[list[float]] = []
    rows = []
    for x, v in zip(X, y):
        k = tuple(np.round(x, _KEY_DECIMALS))
        if k not in keys:
            keys[k] = len(groups)
            groups.append([])
            rows.append(x)
        groups[keys[k]].append(float(v))
    counts = np.array([len(g) for g in groups])
    ss = sum(float(np.sum((np.asarray(g) - np.mean(g)) ** 2)) for g in groups)
    df = int(np.sum(counts - 1))
    return Replicates(np.array(rows), np.array([np.mean(g) for g in groups]), counts,
                      ss / df if df else math.nan, df)


def mean_gradient(model, x, step: float = 1e-4) -> np.ndarray:
    """d(predicted mean)/dx of any model with `predict` (an Emulator, a CoKriging), by central differences."""
    x = np.asarray(x, dtype=float)
    g = np.empty_like(x)
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = step
        g[i] = (model.predict(x + e)[0][0] - model.predict(x - e)[0][0]) / (2 * step)
    return g


class Emulator:
    """GP on the setting means with the seed noise from replicates (module docstring)."""

    def __init__(self, n_restarts: int = 3, seed: int = 0, noise_variance: float | None = None):
        # noise_variance: a spread measured elsewhere (e.g. an earlier study's pooled seed variance),
        # used only when these runs have no replicates
        self.n_restarts, self.seed, self.given_noise = n_restarts, seed, noise_variance

    def fit(self, X, y, kernel=None) -> "Emulator":
        """Fit to runs (X coded settings, y one response per run). With `kernel` (a fitted kernel)
        the hyperparameters are kept, not re-optimised: the batch's kriging-believer steps use it."""
        rep = group_replicates(X, y)
        noise = rep.noise_variance
        if not math.isfinite(noise):
            if self.given_noise is None:
                raise UserError("runs: no setting has two runs (seeds), so the seed noise cannot be "
                                "estimated from replicates; run a setting with 2+ seeds or pass noise_variance")
            noise = float(self.given_noise)
        self.replicates, self.noise_variance = rep, max(noise, 1e-12)
        d = rep.settings.shape[1]
        # work on a standardised response so the kernel bounds mean the same for deg or Pa
        self.y_shift = float(np.mean(rep.means))
        spread = float(np.std(rep.means)) if rep.means.size > 1 else 0.0
        self.y_scale = spread if spread > 0 else math.sqrt(self.noise_variance)
        alpha = self.noise_variance / rep.counts / self.y_scale ** 2
        if kernel is None:
            # the fixed bias term is a vague prior on the constant mean: without it the sample mean
            # of a few settings is treated as known and the sd between them is far too small
            kernel = ConstantKernel(BIAS_VARIANCE, "fixed") + ConstantKernel(1.0, (1e-2, 1e2)) * Matern(
                length_scale=np.full(d, 0.7), length_scale_bounds=(0.05, 50.0), nu=2.5)
            gp = GaussianProcessRegressor(kernel, alpha=alpha, normalize_y=False,
                                          n_restarts_optimizer=self.n_restarts, random_state=self.seed)
        else:
            gp = GaussianProcessRegressor(kernel, alpha=alpha, normalize_y=False, optimizer=None)
        with warnings.catch_warnings(), one_blas_thread():
            # a length scale at its upper bound is a result (that factor is flat or linear here), not
            # a failed fit; scikit-learn warns about it on nearly every few-point fit
            warnings.simplefilter("ignore", ConvergenceWarning)
            gp.fit(rep.settings, (rep.means - self.y_shift) / self.y_scale)
        self.gp = gp
        return self

    @property
    def noise_sd(self) -> float:
        return math.sqrt(self.noise_variance)

    @property
    def kernel(self):
        return self.gp.kernel_

    def predict(self, X) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean response, sd of the mean response, sd of one new run (mean sd and seed noise)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        with one_blas_thread():
            m, s = self.gp.predict(X, return_std=True)
        mean = self.y_shift + self.y_scale * m
        sd_mean = self.y_scale * s
        return mean, sd_mean, np.sqrt(sd_mean ** 2 + self.noise_variance)

    def gradient(self, x, step: float = 1e-4) -> np.ndarray:
        """d(mean)/dx at one coded setting, by central differences (the GP mean is smooth)."""
        return mean_gradient(self, x, step)

    def with_believed(self, X_extra, y_extra) -> "Emulator":
        """The same emulator (same kernel, same noise) with extra pretend runs added: the kriging
        believer's step inside a batch."""
        rep = self.replicates
        X = np.vstack([np.repeat(rep.settings, rep.counts, axis=0), np.atleast_2d(X_extra)])
        # the repeated means keep the fitted means; the pooled variance is fixed explicitly
        y = np.concatenate([np.repeat(rep.means, rep.counts), np.ravel(y_extra)])
        clone = Emulator(self.n_restarts, self.seed, noise_variance=self.noise_variance)
        clone._fit_fixed_noise(X, y, self.gp.kernel_, self.noise_variance, self.y_shift, self.y_scale)
        return clone

    def _fit_fixed_noise(self, X, y, kernel, noise, shift, scale):
        rep = group_replicates(X, y)
        self.replicates = Replicates(rep.settings, rep.means, rep.counts, noise, self.replicates_df_of(rep))
        self.noise_variance, self.y_shift, self.y_scale = noise, shift, scale
        gp = GaussianProcessRegressor(kernel, alpha=noise / rep.counts / scale ** 2, normalize_y=False,
                                      optimizer=None)
        with one_blas_thread():
            gp.fit(rep.settings, (rep.means - shift) / scale)
        self.gp = gp

    @staticmethod
    def replicates_df_of(rep: Replicates) -> int:
        return int(np.sum(rep.counts - 1))

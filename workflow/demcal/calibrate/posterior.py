"""The settings consistent with a measured target: p(x | measured) on the coded box, from emulators.

Prior: uniform on [-1, 1]^d. Likelihood of one response r at x:

    N(measured_r ; mu_r(x), s_meas_r^2 + s_em_r(x)^2 + s_seed_r^2 / n_r)

with mu_r, s_em_r the emulator's mean and sd of the mean response, s_meas_r the measured value's
own standard uncertainty (e.g. the lab's sd / sqrt(repeats)), s_seed_r the pooled seed-to-seed sd
and n_r the number of runs whose mean is to match (None: the mean response itself, no seed term).
Several responses multiply (their noises independent): a second response constrains the same x.

Sampler: self-normalised importance sampling from the prior, with scrambled Sobol points as the
proposal. On a box of 2-5 coded factors with an emulator that costs microseconds a point, 2^14-2^16
prior points cover the band where the response is on target; the weights are exact (no chain to
tune, no burn-in, nothing to diagnose but the effective sample size, which is reported and checked).
An MCMC package (emcee) would add a dependency and convergence questions for no gain here; a very
narrow posterior (ESS below `min_ess`) raises instead of reporting an interval from a handful of
points.

Outputs: 90 % credible intervals per factor (weighted 5 % and 95 % quantiles), the posterior
covariance's eigen-directions with their spread against the prior's (a direction whose spread is
near the prior's, sd 1/sqrt(3), is not identified: the ridge along which the response stays on
target), a resample for the CSV and the pair plot.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.stats import qmc

from demcal.calibrate.emulator import Emulator
from demcal.errors import UserError

PRIOR_SD = 1.0 / math.sqrt(3.0)      # sd of U(-1, 1): the spread of a factor the data do not constrain
LEVEL = 0.90


@dataclass
class Response:
    """One measured response and the emulator of its simulated mean."""
    name: str
    emulator: Emulator
    measured: float
    measured_sd: float                 # standard uncertainty of the measured value (same units)
    runs: int | None = None            # the simulated mean to match is of this many seeds (None: the mean response)
    unit: str = ""

    def __post_init__(self):
        if not math.isfinite(self.measured):
            raise UserError(f"{self.name}.measured: must be finite, got {self.measured!r}")
        if not (math.isfinite(self.measured_sd) and self.measured_sd >= 0):
            raise UserError(f"{self.name}.measured_sd: must be >= 0, got {self.measured_sd!r}")
        if self.runs is not None and self.runs < 1:
            raise UserError(f"{self.name}.runs: must be >= 1 or None, got {self.runs!r}")

    def log_likelihood(self, X: np.ndarray) -> np.ndarray:
        mean, sd_mean, _ = self.emulator.predict(X)
        seed_var = self.emulator.noise_variance / self.runs if self.runs else 0.0
        var = self.measured_sd ** 2 + sd_mean ** 2 + seed_var
        return -0.5 * (self.measured - mean) ** 2 / var - 0.5 * np.log(2 * math.pi * var)


@dataclass
class Posterior:
    factors: list[str]
    bounds: np.ndarray                 # (d, 2) actual units
    points: np.ndarray                 # (N, d) coded prior points
    weights: np.ndarray                # (N,) normalised
    responses: list[str]
    sample: np.ndarray = field(default=None)    # (M, d) coded resample

    @property
    def ess(self) -> float:
        return float(1.0 / np.sum(self.weights ** 2))

    def mean(self) -> np.ndarray:
        return self.weights @ self.points

    def covariance(self) -> np.ndarray:
        c = self.points - self.mean()
        return (c * self.weights[:, None]).T @ c

    def intervals(self, level: float = LEVEL) -> np.ndarray:
        """(d, 2) equal-tailed credible intervals in coded units."""
        lo, hi = (1 - level) / 2, 1 - (1 - level) / 2
        return np.array([weighted_quantiles(self.points[:, j], self.weights, [lo, hi])
                         for j in range(self.points.shape[1])])

    def directions(self) -> list[dict]:
        """Eigen-directions of the posterior covariance, widest first, with sd relative to the prior."""
        vals, vecs = np.linalg.eigh(self.covariance())
        order = np.argsort(vals)[::-1]
        out = []
        for k in order:
            v = vecs[:, k]
            v = v * np.sign(v[np.argmax(np.abs(v))])   # a fixed sign: the largest component positive
            sd = math.sqrt(max(vals[k], 0.0))
            out.append({"vector_coded": v.tolist(), "sd_coded": sd, "sd_over_prior": sd / PRIOR_SD,
                        "identified": bool(sd / PRIOR_SD < 0.5)})
        return out

    def to_actual(self, coded) -> np.ndarray:
        lo, hi = self.bounds[:, 0], self.bounds[:, 1]
        return lo + (np.asarray(coded) + 1.0) * (hi - lo) / 2.0

    def summary(self, level: float = LEVEL) -> dict:
        ci = self.intervals(level)
        actual = np.column_stack([self.to_actual(ci[:, 0]), self.to_actual(ci[:, 1])])
        return {
            "method": "self-normalised importance sampling from the uniform prior (scrambled Sobol)",
            "responses": self.responses,
            "prior_points": int(self.points.shape[0]),
            "effective_sample_size": self.ess,
            "level": level,
            "factors": {
                f: {"interval_coded": ci[j].tolist(), "interval": actual[j].tolist(),
                    "mean_coded": float(self.mean()[j]), "width_over_box": float((ci[j, 1] - ci[j, 0]) / 2.0)}
                for j, f in enumerate(self.factors)},
            "directions": self.directions(),
        }


def weighted_quantiles(values, weights, qs) -> list[float]:
    order = np.argsort(values)
    v, w = np.asarray(values)[order], np.asarray(weights)[order]
    cdf = np.cumsum(w) - 0.5 * w        # midpoint rule: no bias toward either end
    cdf /= np.sum(w)
    return [float(np.interp(q, cdf, v)) for q in qs]


def sample_posterior(responses: list[Response], factors: list[str], bounds, n_points: int = 1 << 15,
                     seed: int = 0, resample: int = 4000, min_ess: float = 200.0) -> Posterior:
    """Importance sampling of p(x | measured responses) with a uniform prior on the box."""
    if not responses:
        raise UserError("responses: at least one measured response is needed")
    b = np.asarray(bounds, dtype=float)
    d = len(factors)
    if b.shape != (d, 2) or np.any(b[:, 1] <= b[:, 0]):
        raise UserError(f"bounds: expected {d} (low < high) pairs for factors {factors}")
    for r in responses:
        try:
            r.emulator.predict(np.zeros((1, d)))
        except ValueError:
            raise UserError(f"{r.name}: its emulator was fitted on another number of factors than {factors}") from None
    X = 2.0 * qmc.Sobol(d, scramble=True, seed=seed).random(n_points) - 1.0
    logw = np.sum([r.log_likelihood(X) for r in responses], axis=0)
    w = np.exp(logw - np.max(logw))
    w /= w.sum()
    post = Posterior(factors, b, X, w, [r.name for r in responses])
    if post.ess < min_ess:
        raise UserError(f"posterior: effective sample size {post.ess:.0f} of {n_points} prior points is below "
                        f"{min_ess:g}: the posterior is too narrow for importance sampling at this size; "
                        f"raise n_points")
    # systematic resampling: a fixed draw per seed, each point copied ~ weight x M times
    rng = np.random.default_rng(seed)
    u = (rng.random() + np.arange(resample)) / resample
    post.sample = X[np.minimum(np.searchsorted(np.cumsum(w), u), n_points - 1)]
    return post


def narrowing(alone: Posterior, joint: Posterior, level: float = LEVEL) -> dict:
    """How much adding responses narrows each factor's interval: joint width / width with the first alone."""
    a, j = alone.intervals(level), joint.intervals(level)
    out = {}
    for k, f in enumerate(alone.factors):
        wa, wj = a[k, 1] - a[k, 0], j[k, 1] - j[k, 0]
        out[f] = {"width_alone_coded": float(wa), "width_joint_coded": float(wj),
                  "ratio": float(wj / wa) if wa > 0 else math.nan}
    return out


# ----------------------------------------------------------------------------- files


def write_posterior(post: Posterior, out_dir, extra: dict | None = None) -> dict:
    """results/calibrated/posterior.{csv,json,png}: the resample (actual units), the summary, the pair plot."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    actual = post.to_actual(post.sample)
    header = ",".join(post.factors)
    np.savetxt(out / "posterior.csv", actual, delimiter=",", header=header, comments="", fmt="%.6g")
    summary = post.summary()
    if extra:
        summary.update(extra)
    (out / "posterior.json").write_text(json.dumps(summary, indent=2) + "\n")
    pair_plot(post, out / "posterior.png")
    return summary


def pair_plot(post: Posterior, out_png, max_points: int = 2000) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = len(post.factors)
    actual = post.to_actual(post.sample[:max_points])
    ci = post.intervals()
    ci_actual = np.column_stack([post.to_actual(ci[:, 0]), post.to_actual(ci[:, 1])])
    fig, axes = plt.subplots(d, d, figsize=(2.2 * d + 1, 2.2 * d + 1), squeeze=False)
    for i in range(d):
        for j in range(d):
            ax = axes[i, j]
            if i == j:
                ax.hist(actual[:, j], bins=30, range=tuple(post.bounds[j]), color="tab:blue", alpha=0.7)
                for v in ci_actual[j]:
                    ax.axvline(v, color="k", lw=0.8, ls="--")
            elif i > j:
                ax.plot(actual[:, j], actual[:, i], ".", ms=1.5, alpha=0.3, color="tab:blue")
                ax.set_ylim(post.bounds[i])
            else:
                ax.axis("off")
                continue
            ax.set_xlim(post.bounds[j])
            if i == d - 1:
                ax.set_xlabel(post.factors[j], fontsize=8)
            if j == 0 and i > 0:
                ax.set_ylabel(post.factors[i], fontsize=8)
            ax.tick_params(labelsize=6)
    fig.suptitle(f"posterior given {', '.join(post.responses)} (90 % intervals dashed; ESS {post.ess:.0f})",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)
    plt.close(fig)

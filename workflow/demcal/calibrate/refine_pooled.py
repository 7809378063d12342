"""The pooled-line refinement rule (`calibration.rule: pooled_line`): the same walk along the model's
line and the same verdict (a 95 % interval of the simulated mean angle inside target +- tolerance),
but the interval is the one of a straight line fitted through *every* refine run, read at the
setting of the last round, instead of that round's own few seeds.

Why (docs/calibration.md, "The pooled-line rule"): the one-setting rule pays the whole interval at
one setting, and its searching rounds are thrown away; pile runs do not share their packing between
settings (docs/mechanisms.md: the pour decorrelates it), so common random numbers buy nothing there
either. Pooling spends every run on the answer.

* Every round simulates the *next* n seeds of one seed list (round k starts where round k-1 ended),
  so every run is an independent draw and a least-squares line over them is valid.
* The line: angle = a + b s over the runs of the kept rounds, with the **model's slope as a prior
  on b** (normal, mean the response surface's slope along the line, sd `slope_prior_share` times
  it; flat on a). Settings close together cannot measure a slope against the seed noise; the
  prior carries it there, and its uncertainty enters the interval in proportion to how far the
  last setting lies from the runs' centre. Settings far apart measure it and the data take over.
  One rule for both, so the walk never switches between a measured and an assumed slope (the
  switch made the 2026-12-21 YADE study hop between settings 0.7 deg apart, docs/calibration.md).
  The seed noise is the replicates' pure error (within settings), which no line assumption
  touches; with three settings or more the line's lack of fit is tested against it (F test) and
  the setting farthest from the last round is dropped when it is significant (curvature far from
  target). A fitted slope of the sign opposite to the model's steers only when it is significant
  (95 %): the model's direction is then wrong-signed there.
* **Pass**: the line's 95 % interval of the mean angle at the last round's setting lies inside
  target +- tolerance (that setting has runs of its own: the answer is always a simulated setting),
  once the noise rests on at least `OWN_MIN - 1` degrees of freedom.
* Next setting: where the line crosses the target (kept within the measured span +- that span, at
  least 0.25, and the box), with as many seeds as make the line's interval there `band_share` x
  tolerance wide, at most as many as the runs so far (so the crossing is re-estimated before most
  of the runs are spent) and at least `min_round`.
* Stops with not_calibrated: the budget (fewer than `min_round` runs left); noise too large (even all
  the budget at one setting would not make the interval fit, judged on the lower 95 % bound of the
  spread once it rests on `min_noise_df` degrees of freedom); the target outside the box (the
  crossing lies beyond the box edge and the edge, measured, is significantly short).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from demcal.calibrate.refine import (CALIBRATED, NOT_CALIBRATED, POSITION_RESOLUTION, REASON_BUDGET, REASON_NOISE,
                                     REASON_OUTSIDE, SIMULATE, Decision, RefinementRule, Round, t95)


OWN_MIN = 8  # the interval passes only once its noise rests on OWN_MIN - 1 degrees of freedom: on
             # fewer the spread is too poorly known (a 4-seed round passed 6 deg off in a synthetic draw)


def _tq(dof: int) -> float:
    """The two-sided 95 % Student quantile on dof degrees of freedom."""
    return t95(dof + 1)


def _spread_low(sd: float, df: int) -> float:
    """The lower 95 % bound of a spread sd estimated on df degrees of freedom."""
    return sd * math.sqrt(df / stats.chi2.ppf(0.975, df))


def _pure_error(x: np.ndarray, y: np.ndarray) -> tuple[float, int]:
    """The replicates' sum of squares within settings, and its degrees of freedom."""
    groups: dict[float, list[float]] = {}
    for xi, yi in zip(x, y):
        groups.setdefault(round(float(xi), 9), []).append(float(yi))
    sse = sum(float(((np.asarray(g) - np.mean(g)) ** 2).sum()) for g in groups.values())
    return sse, len(y) - len(groups)


def _posterior(x: np.ndarray, s2: float, b0: float, tau2: float, y: np.ndarray | None = None):
    """(intercept, slope) posterior of a line through (x, y) at noise variance s2, the slope's prior
    N(b0, tau2), the intercept's flat: its mean (None without y) and covariance."""
    X = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(X.T @ X / s2 + np.diag([0.0, 1.0 / tau2]))
    beta = None if y is None else cov @ (X.T @ y / s2 + np.array([0.0, b0 / tau2]))
    return beta, cov


@dataclass
class Line:
    """A line through the runs of `rounds` with a normal prior on its slope (mean b0, variance tau2),
    the seed noise s2 on dof degrees of freedom (pure error)."""
    x: np.ndarray
    y: np.ndarray
    s2: float
    dof: int
    b0: float
    tau2: float
    rounds: list[Round]

    @property
    def beta(self) -> np.ndarray:
        return _posterior(self.x, self.s2, self.b0, self.tau2, self.y)[0]

    @property
    def slope_sd(self) -> float:
        return math.sqrt(_posterior(self.x, self.s2, self.b0, self.tau2)[1][1, 1])

    def predict(self, s: float) -> tuple[float, float]:
        """(mean angle at s, its 95 % half-width)."""
        beta, cov = _posterior(self.x, self.s2, self.b0, self.tau2, self.y)
        v = np.array([1.0, s])
        return float(v @ beta), _tq(self.dof) * math.sqrt(max(float(v @ cov @ v), 0.0))

    def half_width_after(self, s: float, n: int, sd: float) -> float:
        """The 95 % half-width at s once n more runs are made at s, at a spread sd (its df grow with n)."""
        _, cov = _posterior(np.concatenate([self.x, np.full(n, s)]), sd ** 2, self.b0, self.tau2)
        v = np.array([1.0, s])
        return _tq(self.dof + n) * math.sqrt(max(float(v @ cov @ v), 0.0))


def _positions(rounds: list[Round]) -> np.ndarray:
    return np.concatenate([np.full(r.n, r.position) for r in rounds]) if rounds else np.zeros(0)


def _angles(rounds: list[Round]) -> np.ndarray:
    return np.concatenate([np.asarray(r.angles, float) for r in rounds]) if rounds else np.zeros(0)


def _settings(rounds: list[Round]) -> set[float]:
    return {round(r.position, 9) for r in rounds}


class PooledLineRule(RefinementRule):
    """The refinement along x0 + s d, verified by a line pooled over every refine run, the model's
    slope its prior (module doc). Same constructor as RefinementRule (band_share defaults to 0.9
    here), plus `lof_alpha`, `min_round` and `slope_prior_share`; `max_seeds` caps one round."""

    def __init__(self, *args, band_share: float = 0.9, lof_alpha: float = 0.05, min_round: int = 4,
                 pass_quantile: float = 0.975, slope_prior_share: float = 1.0, **kwargs):
        super().__init__(*args, band_share=band_share, **kwargs)
        self.lof_alpha, self.min_round, self.pass_quantile = lof_alpha, min_round, pass_quantile
        self.slope_prior_share = slope_prior_share

    # ----------------------------------------------------------------- the line

    def line(self, rounds: list[Round], pivot: float) -> Line | None:
        """The line through the kept rounds (lack of fit drops the setting farthest from pivot);
        None while the seed noise rests on no degree of freedom."""
        keep = list(rounds)
        while True:
            x, y = _positions(keep), _angles(keep)
            sse_pure, df_pure = _pure_error(x, y)
            if df_pure < 1 or sse_pure <= 0:
                return None
            n_settings = len(_settings(keep))
            if n_settings >= 3:
                X = np.column_stack([np.ones_like(x), x])
                beta = np.linalg.lstsq(X, y, rcond=None)[0]
                sse = float(((y - X @ beta) ** 2).sum())
                F = ((sse - sse_pure) / (n_settings - 2)) / (sse_pure / df_pure)
                if stats.f.sf(F, n_settings - 2, df_pure) < self.lof_alpha:
                    far = max(keep, key=lambda r: abs(r.position - pivot)).position
                    keep = [r for r in keep if abs(r.position - far) > 1e-9]
                    continue
            tau = self.slope_prior_share * abs(self.model_slope)
            return Line(x, y, sse_pure / df_pure, df_pure, self.model_slope, tau ** 2, keep)

    def steering_slope(self, line: Line) -> float:
        """The fitted slope when it has the model's sign; a contrary one only when the runs make it
        significant (95 %) against the prior: then the model's direction is wrong-signed here (as in
        the one-setting rule's contrary_slope); otherwise the model's slope."""
        b = float(line.beta[1])
        if b * self.model_slope > 0 or abs(b) > _tq(line.dof) * line.slope_sd:
            return b
        return self.model_slope

    # ----------------------------------------------------------------- the rule

    def decide(self, rounds: list[Round]) -> Decision:
        if not rounds:
            return Decision(SIMULATE, 0.0, self.first_seeds, "first round at the model's optimum", seed_offset=0)
        last, used = rounds[-1], self.runs_used(rounds)
        line = self.line(rounds, last.position)
        if line is None:  # no replicate yet: more seeds where we are
            return Decision(SIMULATE, last.position, max(self.min_round, 2),
                            "no seed noise measured yet (no replicates): more seeds here", seed_offset=used)
        n_line, n_set = len(line.y), len(_settings(line.rounds))
        mean, hw = line.predict(last.position)
        hw *= float(stats.t.ppf(self.pass_quantile, line.dof)) / _tq(line.dof)
        where = f"the line through {n_line} runs at {n_set} setting(s)"
        if line.dof >= OWN_MIN - 1 and abs(mean - self.target) + hw <= self.tolerance:
            return Decision(CALIBRATED, last.position, last.n,
                            f"{where} gives {mean:.2f} +- {hw:.2f} deg at the last setting, inside "
                            f"{self.target:g} +- {self.tolerance:g}", seed_offset=used,
                            interval=(mean, hw, n_line, n_set))
        sd, df = math.sqrt(line.s2), line.dof
        # noise too large: even the whole budget at one setting would not fit the interval
        if df >= self.min_noise_df:
            sd_low = _spread_low(sd, df)
            if self.seeds_needed(sd_low, share=1.0) > self.max_runs:
                return Decision(NOT_CALIBRATED, last.position, last.n,
                                f"{REASON_NOISE}: the seed-to-seed spread is {sd:.2f} deg (at least {sd_low:.2f}, "
                                f"95 %); a 95 % interval of +-{self.tolerance:g} deg needs "
                                f"{self.seeds_needed(sd_low, share=1.0)}+ runs, more than the {self.max_runs} allowed",
                                seed_offset=used)
        a, b = map(float, line.beta)
        slope = self.steering_slope(line)
        wanted = (self.target - a) / slope
        measured = [r.position for r in rounds]
        span = max(max(measured) - min(measured), 0.25)
        s_new = min(max(wanted, min(measured) - span, self.s_min), max(measured) + span, self.s_max)
        at_edge = min(abs(s_new - self.s_min), abs(s_new - self.s_max)) < 1e-9 and abs(wanted - s_new) > 1e-9
        # a round's position is read back rounded to the files' resolution, s_new is exact
        if at_edge and any(abs(r.position - s_new) <= POSITION_RESOLUTION for r in rounds):
            m_edge, hw_edge = line.predict(s_new)
            if abs(m_edge - self.target) > hw_edge:
                return Decision(NOT_CALIBRATED, s_new, last.n,
                                f"{REASON_OUTSIDE}: at the box edge the line gives {m_edge:.2f} +- {hw_edge:.2f} "
                                f"deg, the target {self.target:g} lies beyond it", seed_offset=used)
        left = self.max_runs - used
        cap = min(self.max_seeds, max(self.min_round, used), left)
        n = self.min_round
        while n < cap and line.half_width_after(s_new, n, sd) > self.band_share * self.tolerance:
            n += 1
        n = min(n, cap)
        if left >= self.min_round and df >= self.min_noise_df:
            sd_low = _spread_low(sd, df)  # the optimistic spread and every run left at one setting
            if line.half_width_after(s_new, left, sd_low) > self.tolerance:
                return Decision(NOT_CALIBRATED, last.position, last.n,
                                f"{REASON_NOISE}: at a spread of {sd:.2f} deg (at least {sd_low:.2f}, 95 %) even the "
                                f"{left} runs left, all at one setting, would not bring the 95 % interval inside "
                                f"+-{self.tolerance:g} deg", seed_offset=used)
        if n < self.min_round:
            return Decision(NOT_CALIBRATED, last.position, last.n,
                            f"{REASON_BUDGET}: {used} of {self.max_runs} runs used, the next round needs "
                            f"{self.min_round} ({where} gives {mean:.2f} +- {hw:.2f} deg at the last setting)",
                            seed_offset=used, interval=(mean, hw, n_line, n_set))
        return Decision(SIMULATE, s_new, n,
                        f"{where} (slope {b:.2f} +- {line.slope_sd:.2f} deg per unit, model {self.model_slope:.2f}) "
                        f"crosses {self.target:g} at s = {s_new:+.3f}: {n} new seeds there", seed_offset=used)

    @staticmethod
    def runs_used(rounds: list[Round]) -> int:
        """Every round's seeds are new: the runs spent are all of them."""
        return sum(r.n for r in rounds)


RULES = {"one_setting": RefinementRule, "pooled_line": PooledLineRule}

"""The pooled-line refinement rule (`calibration.rule: pooled_line`): the same walk along the model's
line and the same verdict (a 95 % interval of the simulated mean angle inside target +- tolerance),
but the interval is the one of a straight line fitted through *every* refine run, read at the
setting of the last round, instead of that round's own few seeds.

Why (docs/calibration.md, "The pooled-line rule"): the one-setting rule pays the whole interval at
one setting, and its searching rounds are thrown away; pile runs do not share their packing between
settings (docs/mechanisms.md: the pour decorrelates it), so common random numbers buy nothing there
either. Pooling spends every run on the answer: on a synthetic truth with the measured noise it
needs about half the runs and fails far less often within the same budget.

* Every round simulates the *next* n seeds of one seed list (round k starts where round k-1 ended),
  so every run is an independent draw and an ordinary least-squares line over them is valid.
* The line: angle = a + b s over the runs of the kept rounds. With three settings or more its lack
  of fit is tested against the replicates' pure error (F test); when it is significant the setting
  farthest from the last round is dropped and the line fitted again (curvature far from target).
* The slope is usable when it has the model's sign and is significant (95 %); until then the level
  is pooled with the model's slope and a round's own interval may still pass (as in the
  one-setting rule; on at least 8 seeds).
* **Pass**: the line's 95 % interval of the mean angle at the last round's setting,
  prediction +- t(0.975, N-2) se, lies inside target +- tolerance (that setting has runs of its own:
  the answer is always a simulated setting).
* Next setting: where the line crosses the target (kept within the measured span +- that span,
  at least 0.25, and the box), with as many seeds as make the line's predicted interval there
  `band_share` x tolerance wide; while no slope is usable, `first_seeds`.
* Stops with not_calibrated: the budget (the next round would pass `max_runs`); noise too large
  (even all the budget at one setting would not make the interval fit, judged on the lower 95 %
  bound of the spread once it rests on `min_noise_df` degrees of freedom); the target outside the
  box (the crossing lies beyond the box edge and the edge, measured, is significantly short).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from demcal.calibrate.refine import (CALIBRATED, NOT_CALIBRATED, REASON_BUDGET, REASON_NOISE, REASON_OUTSIDE,
                                     SIMULATE, Decision, RefinementRule, Round, t95)


OWN_MIN = 8  # a round's own interval passes only on this many seeds: on fewer its spread rests on too
             # few degrees of freedom (a 4-seed round passed 6 deg off in a synthetic draw)


def _tq(dof: int) -> float:
    """The two-sided 95 % Student quantile on dof degrees of freedom."""
    return t95(dof + 1)


def _spread_low(sd: float, df: int) -> float:
    """The lower 95 % bound of a spread sd estimated on df degrees of freedom."""
    return sd * math.sqrt(df / stats.chi2.ppf(0.975, df))


@dataclass
class Line:
    """An OLS line through the runs of `rounds`: its coefficients, (X'X)^-1, residual variance, dof."""
    beta: np.ndarray
    xtx_inv: np.ndarray
    s2: float
    dof: int
    rounds: list[Round]

    def predict(self, s: float) -> tuple[float, float]:
        """(mean angle at s, its 95 % half-width)."""
        v = np.array([1.0, s])
        return float(v @ self.beta), _tq(self.dof) * math.sqrt(max(self.s2 * float(v @ self.xtx_inv @ v), 0.0))

    def half_width_after(self, s: float, n: int, sd: float) -> float:
        """The 95 % half-width at s once n more runs are made at s (spread sd)."""
        x = np.concatenate([_positions(self.rounds), np.full(n, s)])
        X = np.column_stack([np.ones_like(x), x])
        v = np.array([1.0, s])
        return _tq(len(x) - 2) * sd * math.sqrt(float(v @ np.linalg.inv(X.T @ X) @ v))


def _positions(rounds: list[Round]) -> np.ndarray:
    return np.concatenate([np.full(r.n, r.position) for r in rounds]) if rounds else np.zeros(0)


def _angles(rounds: list[Round]) -> np.ndarray:
    return np.concatenate([np.asarray(r.angles, float) for r in rounds]) if rounds else np.zeros(0)


def _settings(rounds: list[Round]) -> set[float]:
    return {round(r.position, 9) for r in rounds}


class PooledLineRule(RefinementRule):
    """The refinement along x0 + s d, verified by a line pooled over every refine run (module doc).
    Same constructor as RefinementRule (band_share defaults to 0.9 here), plus `lof_alpha` and
    `min_round`; `max_seeds` caps one round."""

    def __init__(self, *args, band_share: float = 0.9, lof_alpha: float = 0.05, min_round: int = 4,
                 pass_quantile: float = 0.975, **kwargs):
        super().__init__(*args, band_share=band_share, **kwargs)
        self.lof_alpha, self.min_round, self.pass_quantile = lof_alpha, min_round, pass_quantile

    # ----------------------------------------------------------------- the line

    def line(self, rounds: list[Round], pivot: float) -> Line | None:
        """The line through the kept rounds (lack of fit drops the setting farthest from pivot);
        None with fewer than two settings or four runs."""
        keep = list(rounds)
        while len(_settings(keep)) >= 2:
            x, y = _positions(keep), _angles(keep)
            if len(y) < 4:
                return None
            X = np.column_stack([np.ones_like(x), x])
            xtx_inv = np.linalg.inv(X.T @ X)
            beta = xtx_inv @ X.T @ y
            sse = float(((y - X @ beta) ** 2).sum())
            groups: dict[float, list[float]] = {}
            for xi, yi in zip(x, y):
                groups.setdefault(round(float(xi), 9), []).append(float(yi))
            sse_pure = sum(float(((np.asarray(g) - np.mean(g)) ** 2).sum()) for g in groups.values())
            df_pure, df_lof = len(y) - len(groups), len(groups) - 2
            if df_lof > 0 and df_pure > 0 and sse_pure > 0:
                F = ((sse - sse_pure) / df_lof) / (sse_pure / df_pure)
                if stats.f.sf(F, df_lof, df_pure) < self.lof_alpha:
                    far = max(keep, key=lambda r: abs(r.position - pivot)).position
                    keep = [r for r in keep if abs(r.position - far) > 1e-9]
                    continue
            return Line(beta, xtx_inv, sse / (len(y) - 2), len(y) - 2, keep)
        return None

    def usable_slope(self, line: Line | None) -> bool:
        if line is None:
            return False
        b, se = float(line.beta[1]), math.sqrt(max(line.s2 * float(line.xtx_inv[1, 1]), 0.0))
        return b * self.model_slope > 0 and abs(b) > _tq(line.dof) * se

    # ----------------------------------------------------------------- the rule

    def decide(self, rounds: list[Round]) -> Decision:
        if not rounds:
            return Decision(SIMULATE, 0.0, self.first_seeds, "first round at the model's optimum", seed_offset=0)
        last, used = rounds[-1], self.runs_used(rounds)
        line = self.line(rounds, last.position)
        sloped = self.usable_slope(line)
        if sloped:
            mean, hw = line.predict(last.position)
            hw *= float(stats.t.ppf(self.pass_quantile, line.dof)) / _tq(line.dof)
            if abs(mean - self.target) + hw <= self.tolerance:
                return Decision(CALIBRATED, last.position, last.n,
                                f"the line through {len(_angles(line.rounds))} runs at {len(_settings(line.rounds))} "
                                f"settings gives {mean:.2f} +- {hw:.2f} deg at the last setting, inside "
                                f"{self.target:g} +- {self.tolerance:g}", seed_offset=used,
                                interval=(mean, hw, len(_angles(line.rounds)), len(_settings(line.rounds))))
            sd = math.sqrt(line.s2)
            df = line.dof
            s_new = (self.target - float(line.beta[0])) / float(line.beta[1])
        else:
            # every run made at the last setting (its rounds pooled: their seeds are all different)
            here = Round(last.position, list(_angles([r for r in rounds if abs(r.position - last.position) < 1e-9])))
            if here.n >= OWN_MIN and self.passes(here):
                return Decision(CALIBRATED, last.position, last.n,
                                f"{here.mean:.2f} +- {here.half_width:.2f} deg (this setting's own {here.n} runs) "
                                f"lies inside {self.target:g} +- {self.tolerance:g}", seed_offset=used,
                                interval=(here.mean, here.half_width, here.n, 1))
            x, y = _positions(rounds), _angles(rounds)
            level = y - self.model_slope * x  # the angle at s = 0, run by run, on the model's slope
            sd = float(np.std(level, ddof=1)) if len(y) > 1 else math.nan
            df = len(y) - 1
            s_new = (self.target - float(level.mean())) / self.model_slope
            if here.n >= 2 and abs(here.mean - self.target) <= self.close_share * self.tolerance:
                # close, and no slope to steer by yet: stay and add the runs its own interval needs
                # (a hand-over already on target: moving by noise would only scatter the runs)
                need = max(self.seeds_needed(here.sd), OWN_MIN)
                if need > here.n:
                    n = min(max(need - here.n, self.min_round), self.max_seeds)
                    if used + n > self.max_runs:
                        return Decision(NOT_CALIBRATED, last.position, last.n,
                                        f"{REASON_BUDGET}: {used} of {self.max_runs} runs used, {n} more needed at "
                                        f"{here.mean:.2f} +- {here.half_width:.2f} deg", seed_offset=used,
                                        interval=(here.mean, here.half_width, here.n, 1))
                    return Decision(SIMULATE, last.position, n,
                                    f"{here.mean:.2f} deg over {here.n} runs is close, no slope yet: {n} more runs "
                                    "here", seed_offset=used)
        # noise too large: even the whole budget at one setting would not fit the interval
        if df >= self.min_noise_df and math.isfinite(sd):
            sd_low = _spread_low(sd, df)
            if self.seeds_needed(sd_low, share=1.0) > self.max_runs:
                return Decision(NOT_CALIBRATED, last.position, last.n,
                                f"{REASON_NOISE}: the seed-to-seed spread is {sd:.2f} deg (at least {sd_low:.2f}, "
                                f"95 %); a 95 % interval of +-{self.tolerance:g} deg needs "
                                f"{self.seeds_needed(sd_low, share=1.0)}+ runs, more than the {self.max_runs} allowed",
                                seed_offset=used)
        measured = [r.position for r in rounds]
        span = max(max(measured) - min(measured), 0.25)
        wanted = s_new
        s_new = min(max(s_new, min(measured) - span, self.s_min), max(measured) + span, self.s_max)
        at_edge = min(abs(s_new - self.s_min), abs(s_new - self.s_max)) < 1e-9 and abs(wanted - s_new) > 1e-9
        if at_edge and sloped and any(abs(r.position - s_new) < 1e-9 for r in rounds):
            mean, hw = line.predict(s_new)
            if abs(mean - self.target) > hw:
                return Decision(NOT_CALIBRATED, s_new, last.n,
                                f"{REASON_OUTSIDE}: at the box edge the line gives {mean:.2f} +- {hw:.2f} deg, "
                                f"the target {self.target:g} lies beyond it", seed_offset=used)
        if sloped:
            n = self.min_round
            while n < self.max_seeds and line.half_width_after(s_new, n, sd) > self.band_share * self.tolerance:
                n += 1
        else:
            n = self.first_seeds
        n = min(n, self.max_seeds)
        if used + n > self.max_runs and sloped and df >= self.min_noise_df:
            # the optimistic spread (its lower 95 % bound) and the whole budget left at one setting
            sd_low = _spread_low(sd, df)
            if line.half_width_after(s_new, self.max_runs - used, sd_low) > self.tolerance:
                return Decision(NOT_CALIBRATED, last.position, last.n,
                                f"{REASON_NOISE}: at a spread of {sd:.2f} deg (at least {sd_low:.2f}, 95 %) even the "
                                f"{self.max_runs - used} runs left, all at one setting, would not bring the 95 % "
                                f"interval inside +-{self.tolerance:g} deg", seed_offset=used)
        if used + n > self.max_runs:
            return Decision(NOT_CALIBRATED, last.position, last.n,
                            f"{REASON_BUDGET}: {used} of {self.max_runs} runs used, the next round needs {n}"
                            + (f" (the line gives {line.predict(last.position)[0]:.2f} +- "
                               f"{line.predict(last.position)[1]:.2f} deg at the last setting)" if sloped else ""),
                            seed_offset=used,
                            interval=((*line.predict(last.position), len(_angles(line.rounds)),
                                       len(_settings(line.rounds))) if sloped else None))
        how = (f"the line through {len(_angles(line.rounds))} runs crosses {self.target:g} at s = {s_new:+.3f}"
               if sloped else f"no significant slope yet: the pooled level on the model's slope "
                              f"{self.model_slope:.2f} deg per unit gives s = {s_new:+.3f}")
        return Decision(SIMULATE, s_new, n, f"{how}: {n} new seeds there", seed_offset=used)

    @staticmethod
    def runs_used(rounds: list[Round]) -> int:
        """Every round's seeds are new: the runs spent are all of them."""
        return sum(r.n for r in rounds)


RULES = {"one_setting": RefinementRule, "pooled_line": PooledLineRule}

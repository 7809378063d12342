"""The refinement rule: from the model's optimum to a setting whose simulated angle is shown, with
95 % confidence, to lie within target +- tolerance, or a plain reason why not within the budget.

Pure decision logic (docs/calibration.md): the caller simulates what it is told and hands back
the angles; the same rounds always give the same decision.

* Each round simulates one setting with the first n seeds of one fixed seed list (common random
  numbers: round j and round k share their first seeds, so the packings cancel in their paired
  difference). Steering uses that: a round of few seeds is read as the best-measured round's mean
  plus the paired difference over their common seeds, free of those seeds' packing effect.
* A round **passes** when the 95 % Student interval of its mean angle lies inside target +- tolerance.
* Otherwise the setting moves along one line, x(s) = x0 + s d, with d the direction in which the
  fitted model says the angle rises fastest at its optimum x0 (unit length, coded units), never
  leaving the design box. The step is (target - mean) / slope, the slope first the model's, then the
  secant actually measured between the last two settings (paired over their common seeds) when it
  is significant and has the model's sign. When the rounds together contradict the model's sign
  (a line through all their runs, seed as a block, with a significant slope of the other sign),
  that measured slope steers: the model's direction is wrong-signed there, and following it walks
  away from the target. A measured bracket (one setting below, one above the target) is never left.
* When the last mean is already close (within `close_share` of the tolerance) the setting stays and seeds
  are added, as many as the pooled seed-to-seed spread says the interval needs to fit inside the
  band; a round only `creep_seeds` short moves instead when those seeds could not bring it inside. While searching, a move is measured with `first_seeds` seeds only, read through the paired
  difference to the best-measured round; once a round had the seeds the interval needs, a
  correction is measured with that many (it lands close, and its own interval decides).
* It stops with **not_calibrated** when: the seeds the interval needs exceed what the budget leaves
  (noise too large for the tolerance), the box edge is reached with the angle still significantly
  short of the target (target outside the box), or the next round would exceed `max_runs`
  (budget spent).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

CALIBRATED, NOT_CALIBRATED, SIMULATE = "calibrated", "not_calibrated", "simulate"
REASON_BUDGET = "budget spent"
REASON_OUTSIDE = "target outside the box"
REASON_NOISE = "noise too large for the tolerance"


def t95(n: int) -> float:
    """Two-sided 95 % Student quantile for a mean of n values (inf below 2)."""
    return float(stats.t.ppf(0.975, n - 1)) if n >= 2 else math.inf


# the resolution of a position in the round files (refine_round rounds it to 6 decimals)
POSITION_RESOLUTION = 1e-6


@dataclass
class Round:
    position: float                  # s along the refinement line
    angles: list[float]              # one per seed, in seed-list order
    setting: list[float] = field(default_factory=list)   # coded levels x(s)

    @property
    def n(self) -> int:
        return len(self.angles)

    @property
    def mean(self) -> float:
        return float(np.mean(self.angles))

    @property
    def sd(self) -> float:
        return float(np.std(self.angles, ddof=1)) if self.n > 1 else math.nan

    @property
    def half_width(self) -> float:
        return t95(self.n) * self.sd / math.sqrt(self.n) if self.n > 1 else math.inf


@dataclass(frozen=True)
class Decision:
    action: str                      # calibrated | not_calibrated | simulate
    position: float | None = None    # where to simulate (simulate), or the verified setting
    n_seeds: int = 0                 # seeds of that round in total (simulate): the first n of the list
    reason: str = ""                 # plain words: why this decision
    seed_offset: int = 0             # the round's seeds are seeds[seed_offset : seed_offset + n_seeds]
                                     # (0 here: every round starts the list again; the pooled-line
                                     # rule's rounds take the next seeds)
    interval: tuple | None = None    # (mean, 95 % half-width, runs, settings) that verified it, or that a stop quotes
                                     # (None here: the last round's own seeds)


@dataclass
class RefinementRule:
    """One refinement along the line x0 + s d inside the coded box [-1, 1]^k."""
    start: np.ndarray                # x0, coded (the model's optimum)
    direction: np.ndarray            # d, the model's gradient at x0 (any length, normalised here)
    model_slope: float               # the model's d(angle)/ds at x0, deg per coded unit along d
    target: float
    tolerance: float
    max_runs: int
    first_seeds: int = 8
    max_seeds: int = 120             # seeds of one setting at most (the seed list's length)
    band_share: float = 0.7          # plan seeds so the half-width takes this share of the tolerance
    close_share: float = 0.75        # a mean this share of the tolerance off is close: add seeds, don't move
    min_noise_df: int = 9            # the spread must rest on this many degrees of freedom before
                                     # "noise too large" is said (4 seeds estimate it poorly)
    creep_seeds: int = 4             # a close round short of its seeds by no more than this moves
                                     # instead, unless the extra seeds could make it pass

    def __post_init__(self):
        self.start = np.asarray(self.start, dtype=float)
        d = np.asarray(self.direction, dtype=float)
        norm = float(np.linalg.norm(d))
        if not norm > 0 or not self.model_slope:
            raise ValueError("the model gives no direction to move in (zero gradient at its optimum)")
        self.direction = d / norm
        self.s_min, self.s_max = self._line_limits()

    # ----------------------------------------------------------------- geometry

    def _line_limits(self) -> tuple[float, float]:
        lo, hi = -math.inf, math.inf
        for x, d in zip(self.start, self.direction):
            if abs(d) < 1e-12:
                continue
            a, b = (-1.0 - x) / d, (1.0 - x) / d
            lo, hi = max(lo, min(a, b)), min(hi, max(a, b))
        return lo, hi

    def setting(self, position: float) -> np.ndarray:
        return np.clip(self.start + position * self.direction, -1.0, 1.0)

    # ----------------------------------------------------------------- statistics

    def pooled_sd(self, rounds: list[Round]) -> float:
        num = sum((r.n - 1) * r.sd ** 2 for r in rounds if r.n > 1)
        df = sum(r.n - 1 for r in rounds if r.n > 1)
        return math.sqrt(num / df) if df else math.nan

    def seeds_needed(self, sd: float, share: float | None = None) -> int:
        """Seeds for the 95 % half-width to be at most share (default band_share) x tolerance at spread sd."""
        if not math.isfinite(sd):
            return self.first_seeds
        goal = (self.band_share if share is None else share) * self.tolerance
        n = 2
        while t95(n) * sd / math.sqrt(n) > goal:
            n += 1
            if n > 100_000:
                break
        return n

    def steering_mean(self, rounds: list[Round]) -> float:
        """The last round's mean, corrected by the common random numbers: a round of few seeds
        carries the packing effect of just those seeds, so its mean is the best-measured round's
        mean plus their paired difference over the seeds they share."""
        last = rounds[-1]
        ref = max(rounds, key=lambda r: r.n)
        if ref.n <= last.n:
            return last.mean
        m = last.n
        return ref.mean + float(np.mean(np.asarray(last.angles[:m]) - np.asarray(ref.angles[:m])))

    def passes(self, r: Round) -> bool:
        return r.n > 1 and abs(r.mean - self.target) + r.half_width <= self.tolerance

    def measured_slope(self, rounds: list[Round]) -> float | None:
        """Secant between the last two settings, paired over their common seeds; None unless it is
        significant (95 %) and has the model's sign."""
        distinct = []
        for r in reversed(rounds):
            if all(abs(r.position - q.position) > 1e-9 for q in distinct):
                distinct.append(r)
            if len(distinct) == 2:
                break
        if len(distinct) < 2:
            return None
        a, b = distinct[1], distinct[0]
        m = min(a.n, b.n)
        if m < 2:
            return None
        diff = np.asarray(b.angles[:m]) - np.asarray(a.angles[:m])
        ds = b.position - a.position
        se = float(np.std(diff, ddof=1)) / math.sqrt(m)
        slope = float(diff.mean()) / ds
        significant = abs(diff.mean()) > t95(m) * se
        return slope if significant and slope * self.model_slope > 0 else None

    def contrary_slope(self, rounds: list[Round]) -> float | None:
        """The slope along the line measured by every setting's runs together (angle = seed effect +
        b s, least squares: the settings share their first seeds, so the seed is a block), when it is
        significant (95 %) and has the sign opposite to the model's; None otherwise. Then the model's
        direction is wrong-signed here: in YADE (2026-12-25, the lift-30 single-fidelity search's
        hand-over) the model's +5.7 deg per unit sent the rounds down the line while the angle rose
        41.8 -> 45.7 -> 61.4 deg to the box edge; these runs gave -12.9 +- 3.8."""
        widest: dict[float, Round] = {}
        for r in rounds:  # a setting's round with the most seeds holds the runs of every round there
            key = round(r.position / POSITION_RESOLUTION)
            if key not in widest or r.n > widest[key].n:
                widest[key] = r
        if len(widest) < 2:
            return None
        runs = [(r.position, i, a) for r in widest.values() for i, a in enumerate(r.angles)]
        seeds = sorted({i for _, i, _ in runs})
        X = np.array([[s] + [float(i == k) for k in seeds] for s, i, _ in runs])
        y = np.array([a for _, _, a in runs])
        beta, _, rank, _ = np.linalg.lstsq(X, y, rcond=None)
        dof = len(y) - rank
        if dof < 2:
            return None
        resid = y - X @ beta
        var = float(resid @ resid) / dof * np.linalg.pinv(X.T @ X)[0, 0]
        slope = float(beta[0])
        significant = var > 0 and abs(slope) > float(stats.t.ppf(0.975, dof)) * math.sqrt(var)
        return slope if significant and slope * self.model_slope < 0 else None

    # ----------------------------------------------------------------- the rule

    def decide(self, rounds: list[Round]) -> Decision:
        if not rounds:
            return Decision(SIMULATE, 0.0, self.first_seeds, "first round at the model's optimum")
        last = rounds[-1]
        used = self.runs_used(rounds)
        if self.passes(last):
            return Decision(CALIBRATED, last.position, last.n,
                            f"{last.mean:.2f} +- {last.half_width:.2f} deg lies inside "
                            f"{self.target:g} +- {self.tolerance:g}")
        sd = self.pooled_sd(rounds)
        df = sum(r.n - 1 for r in rounds if r.n > 1)
        # even a setting exactly on target needs its interval within +-tolerance; judged on the
        # lower 95 % bound of the spread, so that a few seeds that happen to scatter do not end it
        sd_low = sd * math.sqrt(df / stats.chi2.ppf(0.975, df)) if df >= self.min_noise_df else 0.0
        if self.seeds_needed(sd_low, share=1.0) > self.max_seeds:
            return Decision(NOT_CALIBRATED, last.position, last.n,
                            f"{REASON_NOISE}: the seed-to-seed spread is {sd:.2f} deg (at least {sd_low:.2f}, 95 %); "
                            f"a 95 % interval of +-{self.tolerance:g} deg needs "
                            f"{self.seeds_needed(sd_low, share=1.0)}+ seeds at one setting, more than the "
                            f"{self.max_seeds} allowed")
        need = min(max(self.seeds_needed(sd), self.first_seeds), self.max_seeds)
        budget_left = self.max_runs - used
        offset = self.steering_mean(rounds) - self.target
        if self._add_seeds_here(offset, last.n, need, sd):  # close: stay, add seeds
            extra = need - last.n
            if extra > budget_left:
                return self._out_of_budget(last, used, extra, budget_left, sd, need)
            return Decision(SIMULATE, last.position, need,
                            f"mean {last.mean:.2f} deg is close; the interval +-{last.half_width:.2f} is too wide: "
                            f"{need} seeds")
        slope = self.measured_slope(rounds) or self.contrary_slope(rounds) or self.model_slope
        s_new = last.position - offset / slope
        s_new = self._within_bracket(rounds, s_new)
        s_new = min(max(s_new, self.s_min), self.s_max)
        # positions come back from the round files rounded to 6 decimals (refine_round: the point
        # id): compared at 1e-9, a round at the box edge read back was 'not at the edge' and a move
        # to the edge re-proposed the same point and seeds until the round cap (seen in YADE,
        # 2026-12-25, sequential_expensive-0: 37 identical rounds)
        at_edge = min(abs(last.position - self.s_min), abs(last.position - self.s_max)) <= POSITION_RESOLUTION
        if abs(s_new - last.position) <= POSITION_RESOLUTION:
            if at_edge and last.n < need:  # the box edge, measured with too few seeds to tell
                if need - last.n > budget_left:
                    return self._out_of_budget(last, used, need - last.n, budget_left, sd, need)
                return Decision(SIMULATE, last.position, need, "at the box edge: the seeds the interval needs")
            if at_edge and abs(offset) > last.half_width:
                return Decision(NOT_CALIBRATED, last.position, last.n,
                                f"{REASON_OUTSIDE}: at the box edge the angle is {last.mean:.2f} +- "
                                f"{last.half_width:.2f} deg, the target {self.target:g} lies beyond it")
            if last.n >= self.max_seeds:
                return Decision(NOT_CALIBRATED, last.position, last.n,
                                f"{REASON_NOISE}: {last.n} seeds at this setting give {last.mean:.2f} +- "
                                f"{last.half_width:.2f} deg, not inside {self.target:g} +- {self.tolerance:g}")
            n_next = max(need, min(last.n + self.first_seeds, self.max_seeds))
            if n_next - last.n > budget_left:
                return self._out_of_budget(last, used, n_next - last.n, budget_left, sd, need)
            return Decision(SIMULATE, last.position, n_next, "cannot move further: more seeds decide it")
        # while searching, a move is measured with few seeds (the paired difference to the best-
        # measured round steers); once a round had the seeds the interval needs, a correction is
        # measured with as many: it lands close, and its own interval decides
        most = max(r.n for r in rounds)
        # (a best round within creep_seeds of its need counts as having them)
        n_next = self.first_seeds if most < need - self.creep_seeds else max(need, most)  # the best round's seeds
        if n_next > budget_left:
            return self._out_of_budget(last, used, n_next, budget_left, sd, need)
        overturned = " (measured; the model's sign is contradicted)" if slope * self.model_slope < 0 else ""
        return Decision(SIMULATE, s_new, n_next,
                        f"mean {last.mean:.2f} deg (steering {offset + self.target:.2f}) is {offset:+.2f} off; "
                        f"slope {slope:.2f} deg per unit{overturned}: move to s = {s_new:+.3f}")

    def _add_seeds_here(self, offset: float, n: int, need: int, sd: float) -> bool:
        """Stay and add seeds when the estimate is close and the round is short of the seeds its
        interval needs. A round only a few seeds short (the pooled spread drifted) stays only if
        the expected interval at `need` seeds could pass with this mean: otherwise the mean has to
        move, and a few more seeds per round would only creep (the default study's rounds 2-5)."""
        if abs(offset) > self.close_share * self.tolerance or n >= need:
            return False
        if need - n > self.creep_seeds:
            return True
        return abs(offset) + t95(need) * sd / math.sqrt(need) <= self.tolerance

    def _within_bracket(self, rounds: list[Round], s_new: float) -> float:
        """Keep s_new between the nearest settings measured significantly below and above target."""
        steer = [(r.position, self.steering_mean(rounds[: i + 1])) for i, r in enumerate(rounds)]
        below = [p for p, m in steer if m < self.target - self.tolerance / 2]
        above = [p for p, m in steer if m > self.target + self.tolerance / 2]
        if not below or not above:
            return s_new
        ordered = sorted((min(below, key=lambda p: abs(p - s_new)), min(above, key=lambda p: abs(p - s_new))))
        return min(max(s_new, ordered[0]), ordered[1])

    def _out_of_budget(self, last, used, wanted, left, sd, need) -> Decision:
        return Decision(NOT_CALIBRATED, last.position, last.n,
                        f"{REASON_BUDGET}: {used} of {self.max_runs} runs used, the next round needs {wanted} "
                        f"(last mean {last.mean:.2f} +- {last.half_width:.2f} deg, spread {sd:.2f} deg)")

    @staticmethod
    def runs_used(rounds: list[Round]) -> int:
        """DEM runs spent: a round at an earlier round's setting reuses that round's seeds (the
        first n of one seed list), so a setting costs the most seeds any round there asked for; a
        return with fewer seeds than before costs nothing (it once subtracted, found 2026-12-21)."""
        most: dict[float, int] = {}
        for r in rounds:
            key = round(r.position, 9)
            most[key] = max(most.get(key, 0), r.n)
        return sum(most.values())


def run_refinement(rule: RefinementRule, simulate, max_rounds: int = 50) -> tuple[Decision, list[Round]]:
    """Drive the rule with `simulate(setting, n_seeds, first) -> angles of seeds first .. first+n-1`
    of one seed list (a round at a setting already simulated gets the earlier angles back plus the
    new seeds); `first` is the decision's seed_offset (always 0 for this rule)."""
    rounds: list[Round] = []
    for _ in range(max_rounds):
        dec = rule.decide(rounds)
        if dec.action != SIMULATE:
            return dec, rounds
        x = rule.setting(dec.position)
        rounds.append(Round(dec.position, list(simulate(x, dec.n_seeds, dec.seed_offset)), list(map(float, x))))
    return Decision(NOT_CALIBRATED, rounds[-1].position, rounds[-1].n, f"{REASON_BUDGET}: {max_rounds} rounds"), rounds

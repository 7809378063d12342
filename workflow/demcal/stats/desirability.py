"""Derringer-Suich desirability optimisation over the coded factor box, multi-start.

Individual desirabilities (Derringer & Suich 1980; the same forms Design-Expert uses), limits L < U:

* ``maximize``: 0 below L, ((y - L) / (U - L))^w between, 1 above U.
* ``minimize``: 1 below L, ((U - y) / (U - L))^w between, 0 above U.
* ``target`` T:  ((y - L) / (T - L))^s for L <= y <= T, ((U - y) / (U - T))^t for T <= y <= U, 0 outside.
* ``in_range``: 1 inside [L, U], 0 outside.

Overall D = (prod d_i^r_i)^(1 / sum r_i), r_i the importance (1..5, Design-Expert's "+" to "+++++").

Choice for the *target* band (documented because it sets how fast d falls off): by default L and U
are the smallest and largest observed response in the design (Design-Expert's default limits);
``target_goal(..., half_width=h)`` uses T - h .. T + h instead.  With s = t = 1 and the paper's
data (L = 29.02, U = 43.62 deg) a prediction 0.01 deg off 37.36 has d = 0.998, so "d >= 0.99" means
"within about 0.06 deg of the target".

One target on one response cannot pin several factors: the solutions form a (k-1)-dimensional set.
``optimise`` therefore starts from many seeded random points, keeps every *distinct* optimum
(coded distance >= ``min_distance``) and ranks them (desirability, then closeness to the design
centre, where the model is best supported); ``underdetermination_note`` says so in words.
Factors that no model term uses and no goal names are held at their centre (they cannot matter).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.optimize import minimize

from demcal.errors import UserError

GOALS = ("target", "minimize", "maximize", "in_range")


@dataclass
class Goal:
    name: str                      # a response name (key of ``fits``) or a factor name (actual units)
    kind: str                      # one of GOALS
    low: float
    high: float
    target: float | None = None
    weight: float = 1.0            # exponent w (or s, the lower-side exponent for a target)
    weight_high: float | None = None  # t, the upper-side exponent for a target (default = weight)
    importance: int = 3

    def __post_init__(self):
        if self.kind not in GOALS:
            raise UserError(f"goal for {self.name}: kind must be one of {', '.join(GOALS)}")
        if not self.low < self.high:
            raise UserError(f"goal for {self.name}: lower limit {self.low:g} must be below upper {self.high:g}")
        if self.kind == "target" and not (self.target is not None and self.low <= self.target <= self.high):
            raise UserError(f"goal for {self.name}: target {self.target} must lie within "
                            f"[{self.low:g}, {self.high:g}]")
        if not 1 <= self.importance <= 5:
            raise UserError(f"goal for {self.name}: importance must be 1..5")

    def d(self, y: np.ndarray) -> np.ndarray:
        y = np.asarray(y, dtype=float)
        L, U = self.low, self.high
        if self.kind == "in_range":
            return ((y >= L) & (y <= U)).astype(float)
        if self.kind == "maximize":
            return np.clip((y - L) / (U - L), 0, 1) ** self.weight
        if self.kind == "minimize":
            return np.clip((U - y) / (U - L), 0, 1) ** self.weight
        T, t = self.target, self.weight if self.weight_high is None else self.weight_high
        lo = np.clip((y - L) / (T - L), 0, 1) ** self.weight if T > L else (y >= T).astype(float)
        hi = np.clip((U - y) / (U - T), 0, 1) ** t if U > T else (y <= T).astype(float)
        return np.where(y <= T, lo, hi)

    def violation(self, y: np.ndarray) -> np.ndarray:
        """Distance outside [L, U], to steer starts where d = 0 back into the band."""
        y = np.asarray(y, dtype=float)
        return np.maximum(self.low - y, 0) + np.maximum(y - self.high, 0)


def target_goal(fit, target: float, half_width: float | None = None, weight: float = 1.0,
                importance: int = 3) -> Goal:
    """Target goal on ``fit.response``; band = observed response range unless ``half_width`` given."""
    if half_width is not None:
        if half_width <= 0:
            raise UserError("target half-width must be > 0")
        low, high = target - half_width, target + half_width
    else:
        y = fit.fitted + fit.residuals
        low, high = float(y.min()), float(y.max())
        if not low <= target <= high:
            raise UserError(f"target {target:g} lies outside the observed {fit.response} range "
                            f"{low:g}..{high:g}: the model cannot be trusted there (give a half-width "
                            "to optimise anyway)")
    return Goal(fit.response, "target", low, high, target=target, weight=weight, importance=importance)


class _Problem:
    """Evaluates predictions and desirability at coded points."""

    def __init__(self, fits: dict, factors: pd.DataFrame, goals: list[Goal]):
        self.fits, self.goals = fits, goals
        self.names = list(factors["factor"])
        self.centre = ((factors["low"] + factors["high"]) / 2).to_numpy(dtype=float)
        self.half = ((factors["high"] - factors["low"]) / 2).to_numpy(dtype=float)
        for g in goals:
            if g.name not in fits and g.name not in self.names:
                raise UserError(f"goal names '{g.name}', which is neither a response nor a factor")
        if not goals:
            raise UserError("no goals to optimise")
        self.used = {f for fit in fits.values() for t in fit.terms for f in _factors_of(t)}

    def values(self, coded: np.ndarray) -> dict[str, np.ndarray]:
        coded = np.atleast_2d(coded)
        out = {}
        for r, f in self.fits.items():
            cols = [self.names.index(n) for n in f.factors]
            out[r] = f.predict_array(coded[:, cols])
        actual = self.centre + coded * self.half
        out.update({n: actual[:, i] for i, n in enumerate(self.names)})
        return out

    def desirability(self, coded: np.ndarray) -> tuple[np.ndarray, dict]:
        v = self.values(coded)
        ds = {g.name: g.d(v[g.name]) for g in self.goals}
        r = np.array([g.importance for g in self.goals], dtype=float)
        logs = np.array([np.log(np.maximum(ds[g.name], 1e-300)) for g in self.goals])
        D = np.exp((r[:, None] * logs).sum(axis=0) / r.sum())
        D[np.any(np.array([ds[g.name] for g in self.goals]) == 0, axis=0)] = 0.0
        return D, {**v, **{f"d_{k}": d for k, d in ds.items()}}

    def objective(self, x: np.ndarray) -> float:
        D, v = self.desirability(x)
        if D[0] > 0:
            return -float(D[0])
        return float(sum(g.violation(v[g.name])[0] / (g.high - g.low) for g in self.goals))


def optimise(fits: dict, factors: pd.DataFrame, goals: list[Goal], n_starts: int = 200, seed: int = 0,
             min_distance: float = 0.1, min_desirability: float = 0.0) -> pd.DataFrame:
    """Maximise D over the coded box [-1, 1]^k from ``n_starts`` seeded random starts.

    ``fits`` maps response name -> object with ``predict(coded DataFrame)`` (an ``RSMFit``);
    ``factors`` has columns factor, low, high (actual units).  Returns distinct solutions with
    D >= ``min_desirability``, ranked: columns rank, factors (actual units), ``coded_<factor>``,
    each response's prediction, ``d_<goal>`` and ``desirability``.
    """
    prob = _Problem(fits, factors, goals)
    k = len(prob.names)
    # Factors no model uses and no goal names stay at the centre: moving them changes nothing.
    active = [i for i, n in enumerate(prob.names) if n in prob.used or any(g.name == n for g in goals)]
    rng = np.random.default_rng(seed)
    starts = rng.uniform(-1, 1, size=(n_starts, k))
    found = []
    for x0 in starts:
        full = np.zeros(k)

        def f(xa):
            full[active] = xa
            return prob.objective(full)

        # Powell needs no gradient, which matters because a target desirability has a kink at T.
        res = minimize(f, x0[active], method="Powell", bounds=[(-1, 1)] * len(active),
                       options={"xtol": 1e-10, "ftol": 1e-14, "maxfev": 20000})
        x = np.zeros(k)
        x[active] = np.clip(res.x, -1, 1)
        found.append(x)
    found = np.array(found)
    D, _ = prob.desirability(found)
    order = np.lexsort((np.linalg.norm(found, axis=1), -np.round(D, 9)))
    kept: list[int] = []
    for i in order:
        if D[i] < min_desirability:
            continue
        if all(np.linalg.norm(found[i] - found[j]) >= min_distance for j in kept):
            kept.append(i)
    return solutions_table(prob, found[kept])


def solutions_table(prob: _Problem, coded: np.ndarray) -> pd.DataFrame:
    coded = np.atleast_2d(coded).reshape(-1, len(prob.names))
    D, v = prob.desirability(coded) if len(coded) else (np.array([]), {})
    out = pd.DataFrame({"rank": np.arange(1, len(coded) + 1)})
    for i, n in enumerate(prob.names):
        out[n] = prob.centre[i] + coded[:, i] * prob.half[i]
    for i, n in enumerate(prob.names):
        out[f"coded_{n}"] = coded[:, i]
    for r in prob.fits:
        out[f"predicted_{r}"] = v.get(r, [])
    for g in prob.goals:
        out[f"d_{g.name}"] = v.get(f"d_{g.name}", [])
    out["desirability"] = D
    return out


def evaluate(fits: dict, factors: pd.DataFrame, goals: list[Goal], point: dict[str, float]) -> pd.DataFrame:
    """Predictions and desirability at one point given in actual units (e.g. a published optimum)."""
    prob = _Problem(fits, factors, goals)
    missing = [n for n in prob.names if n not in point]
    if missing:
        raise UserError(f"point lacks factor(s) {', '.join(missing)}")
    coded = (np.array([point[n] for n in prob.names], dtype=float) - prob.centre) / prob.half
    return solutions_table(prob, coded)


def underdetermination_note(fits: dict, factors: pd.DataFrame, goals: list[Goal], n_solutions: int) -> str:
    """Plain-words warning when the goals cannot pin the factors to one point."""
    names = list(factors["factor"])
    used = {f for fit in fits.values() for t in fit.terms for f in _factors_of(t)}
    free = [n for n in names if n not in used and not any(g.name == n for g in goals)]
    n_target = sum(g.kind == "target" for g in goals if g.name in fits)
    lines = []
    if n_target and n_target < len(names):
        lines.append(f"{n_target} target response(s) cannot pin {len(names)} factors: the factor settings "
                     f"that hit the target form a {len(names) - n_target}-dimensional set, not one point. "
                     f"{n_solutions} distinct solutions from that set are listed; choose among them with "
                     "another response (e.g. bending strength) or prior knowledge of the material.")
    if free:
        lines.append(f"{', '.join(free)} ha{'s' if len(free) == 1 else 've'} no term in the model: any value "
                     "in range gives the same prediction; the solutions list it at the centre of its range.")
    return "\n".join(lines)


def _factors_of(term: str):
    from demcal.stats.rsm import term_factors
    return term_factors(term)

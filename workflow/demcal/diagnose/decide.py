"""Which physics did the model leave out? The decision rule of issue 16, on the linearised picture:
each located segment's residual (recorded - simulated mean, with its standard error) against what
the baseline parameters can still absorb and what each candidate mechanism's signature adds.

    r  ~  J a  +  s_m b,        a in the baseline box, b in [0, 1]

r: residuals (n segments), se their standard errors (demcal.diagnose.noise); J: d(segment)/d(baseline
parameter) per unit of each parameter's coded range (n x p), and the bounds of a that keep the
parameters in their box; s_m: the segment change per unit strength of mechanism m (its signature:
strength 1 = its documented range's top), b its strength. Fits are weighted least squares with
bounds (scipy.optimize.lsq_linear); chi2 = sum(((r - J a - s b)/se)^2).

The rule, fixed before any twin was diagnosed (docs/diagnosis.md, "Deciding"):
1. **No structural mismatch** when the residuals are within noise before anything is refitted
   (chi2 of r below the chi2(n) (1 - alpha) quantile), or when the baseline parameters alone absorb
   them (chi2 after refitting a below that quantile at max(n - p, 1) degrees of freedom): then it is
   a parameter error, re-calibrate, and `mechanism` is null (with n <= p always, and said so).
2. Each candidate scores dAIC = chi2_baseline - chi2_m - 2 (one more parameter, its strength).
3. A candidate is **accepted** only if dAIC >= `AIC_GAIN` (10: "essentially no support" left for the
   model without it, Burnham & Anderson 2002, sec. 2.6), at least `FLAGGED_SHARE` (half) of its chi2
   gain lies in the flagged segments, and, refitted without one held-out test, it predicts that test
   better than the baseline refitted the same way, or within that test's noise and the refit's own
   uncertainty (prediction chi2 below the chi2(n_held) (1 - alpha) quantile; a test the mechanism
   does not act on cannot improve): the
   gain is not bought by fitting the noise of the segments it was fitted to. A baseline parameter
   that only the held-out test constrains is fitted on it (profiled out), not predicted.
4. Two accepted candidates within `TIE_AIC` (2) of each other are a **tie**: it is reported with the
   segment that separates their signatures most (in units of its noise), i.e. the recording to take.
5. Accepted none while rule 1 did not hold: **unexplained** (a mismatch no mechanism in the library
   explains).
The refit here is linear in the signatures; demcal.diagnose.diagnosis confirms it by re-simulating
at the refitted setting.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import stats
from scipy.optimize import lsq_linear

from demcal.errors import UserError

AIC_GAIN = 10.0
FLAGGED_SHARE = 0.5
TIE_AIC = 2.0
NO_MISMATCH, PARAMETER_ERROR, NAMED, TIE, UNEXPLAINED = (
    "no structural mismatch", "parameter error", "named", "tie", "unexplained")


@dataclass
class Fit:
    chi2: float
    baseline_step: np.ndarray   # a: the baseline parameters' change, coded units
    strength: float             # b (0 for the baseline-only fit)
    contributions: np.ndarray   # per segment ((r - fit)/se)^2


@dataclass
class Candidate:
    name: str
    fit: Fit
    d_aic: float
    flagged_share: float        # share of the chi2 gain inside the flagged segments
    held_out_gain: float | None  # chi2 drop on the held-out test (None: no held-out test given)
    held_out_chi2: float | None  # its prediction chi2 (noise + refit uncertainty) ...
    held_out_limit: float | None  # ... and the chi2(n_held) (1 - alpha) quantile it must stay under
    accepted: bool
    why: str


@dataclass
class Decision:
    verdict: str
    mechanism: str | None       # a mechanism's name, "unexplained", or None
    chi2_before: float
    baseline: Fit
    candidates: list[Candidate] = field(default_factory=list)
    separating_segment: str | None = None
    summary: str = ""


def _fit(r, se, J, lower, upper, s=None) -> Fit:
    cols = [J] if s is None else [J, s[:, None]]
    A = np.hstack(cols) if J.size or s is not None else np.zeros((r.size, 0))
    lo = np.asarray(lower, float) if s is None else np.append(lower, 0.0)
    hi = np.asarray(upper, float) if s is None else np.append(upper, 1.0)
    if A.shape[1] == 0:
        res = r / se
        return Fit(float(res @ res), np.zeros(0), 0.0, res ** 2)
    sol = lsq_linear(A / se[:, None], r / se, bounds=(lo, hi), method="bvls")
    res = (r - A @ sol.x) / se
    step = sol.x if s is None else sol.x[:-1]
    return Fit(float(res @ res), step, 0.0 if s is None else float(sol.x[-1]), res ** 2)


def _check(r, se, J, names, signatures, flagged, lower, upper):
    n = r.size
    if se.shape != (n,) or not (np.isfinite(se).all() and (se > 0).all()):
        raise UserError("decide: every segment needs a positive, finite standard error")
    if J.shape[0] != n or len(lower) != J.shape[1] or len(upper) != J.shape[1]:
        raise UserError(f"decide: the baseline sensitivities must be {n} x p with p bounds each side")
    if flagged.shape != (n,):
        raise UserError("decide: one flagged mark per segment")
    for m, s in signatures.items():
        if np.asarray(s).shape != (n,):
            raise UserError(f"decide: the signature of {m} has {np.asarray(s).size} values for {n} segments")
    if len(names) != n:
        raise UserError("decide: one name per segment")


def decide(residual, se, names, *, baseline_sensitivity, baseline_lower, baseline_upper,
           signatures: dict, flagged, held_out=None, alpha: float = 0.05) -> Decision:
    """residual, se, names, flagged: per segment; baseline_sensitivity (n x p) with the bounds of
    the coded step each parameter may take; signatures: {mechanism: (n,) per unit strength};
    held_out: boolean mask of the segments of one test kept out of a second refit."""
    r, se = np.asarray(residual, float), np.asarray(se, float)
    J = np.asarray(baseline_sensitivity, float).reshape(r.size, -1)
    flagged = np.asarray(flagged, bool)
    _check(r, se, J, names, signatures, flagged, baseline_lower, baseline_upper)
    n, p = r.size, J.shape[1]
    before = _fit(r, se, np.zeros((n, 0)), [], [])
    base = _fit(r, se, J, baseline_lower, baseline_upper)
    if before.chi2 <= stats.chi2.ppf(1 - alpha, n):
        return Decision(NO_MISMATCH, None, before.chi2, base,
                        summary=f"No structural mismatch: the {n} segment residuals are within noise "
                                f"(chi2 {before.chi2:.1f} on {n} df, p = {stats.chi2.sf(before.chi2, n):.3g}).")
    if base.chi2 <= stats.chi2.ppf(1 - alpha, max(n - p, 1)):
        few = (f" With {n} segment(s) and {p} re-tunable parameters the recordings cannot tell a missing "
               "mechanism from a parameter error at all: record more (curves, photos)." if n <= p else "")
        return Decision(PARAMETER_ERROR, None, before.chi2, base,
                        summary=f"No structural mismatch shown: re-tuning the baseline parameters absorbs the "
                                f"misfit (chi2 {before.chi2:.1f} -> {base.chi2:.1f} on {max(n - p, 1)} df): a "
                                f"parameter error, re-calibrate.{few}")
    held = None if held_out is None else np.asarray(held_out, bool)
    cands = [_candidate(m, np.asarray(s, float), r, se, J, baseline_lower, baseline_upper, base, flagged, held, alpha)
             for m, s in signatures.items()]
    cands.sort(key=lambda c: -c.d_aic)
    accepted = [c for c in cands if c.accepted]
    dec = Decision(UNEXPLAINED, "unexplained", before.chi2, base, cands)
    if not accepted:
        best = cands[0] if cands else None
        dec.summary = ("A mismatch that no mechanism in the library explains: the baseline parameters leave "
                       f"chi2 {base.chi2:.1f} on {n - p} df" +
                       (f"; the best candidate, {best.name}, fails: {best.why}." if best else "."))
        return dec
    top = accepted[0]
    rivals = [c for c in accepted[1:] if top.d_aic - c.d_aic < TIE_AIC]
    if rivals:
        other = rivals[0]
        gap = np.abs(signatures[top.name] * top.fit.strength - signatures[other.name] * other.fit.strength) / se
        dec.verdict, dec.mechanism, dec.separating_segment = TIE, None, names[int(np.argmax(gap))]
        dec.summary = (f"A tie: {top.name} (dAIC {top.d_aic:.1f}) and {other.name} ({other.d_aic:.1f}) explain the "
                       f"misfit alike; the segment that separates them most is {dec.separating_segment}: "
                       f"record it (or more replicates of it) to decide.")
        return dec
    dec.verdict, dec.mechanism = NAMED, top.name
    dec.summary = (f"The model leaves out {top.name}: at strength {top.fit.strength:.2f} of its range it lowers "
                   f"chi2 from {base.chi2:.1f} to {top.fit.chi2:.1f} (dAIC {top.d_aic:.1f}), "
                   f"{100 * top.flagged_share:.0f} % of the gain in the flagged segments"
                   + ("" if top.held_out_gain is None else
                      f", and it improves the held-out test's prediction by {top.held_out_gain:.1f} in chi2"
                      if top.held_out_gain > 0 else
                      f", and it predicts the held-out test within its noise (prediction chi2 {top.held_out_chi2:.1f} "
                      f"<= {top.held_out_limit:.1f}; no better than the baseline there, which it does not act on "
                      f"or only slightly)") + ".")
    return dec


def _candidate(name, s, r, se, J, lower, upper, base: Fit, flagged, held, alpha) -> Candidate:
    fit = _fit(r, se, J, lower, upper, s)
    d_aic = base.chi2 - fit.chi2 - 2.0
    gain = base.contributions - fit.contributions
    total = float(gain.sum())
    share = float(gain[flagged].sum() / total) if total > 0 else 0.0
    held_gain, held_ok, chi2_held, limit = None, True, None, None
    if held is not None and held.any() and (~held).any():
        keep = ~held
        lo, hi = np.asarray(lower, float), np.asarray(upper, float)
        # a baseline parameter that moves none of the kept segments but the held-out test (e.g. the
        # bonds' force_factor when the mat is held out) is not predicted by the refit: it is fitted
        # on the held-out test itself (profiled out), so the check is of the mechanism's prediction
        # and not of an arbitrary value of that parameter
        nuis = (np.abs(J[keep]).sum(axis=0) == 0) & (np.abs(J[held]).sum(axis=0) > 0)
        own = ~nuis
        b0 = _fit(r[keep], se[keep], J[keep][:, own], lo[own], hi[own])
        b1 = _fit(r[keep], se[keep], J[keep][:, own], lo[own], hi[own], s[keep])
        pred0 = r[held] - J[held][:, own] @ b0.baseline_step
        pred1 = r[held] - J[held][:, own] @ b1.baseline_step - s[held] * b1.strength
        if nuis.any():
            Jn = J[held][:, nuis]
            pred0 = pred0 - Jn @ _fit(pred0, se[held], Jn, lo[nuis], hi[nuis]).baseline_step
            pred1 = pred1 - Jn @ _fit(pred1, se[held], Jn, lo[nuis], hi[nuis]).baseline_step
        held_gain = float(((pred0 / se[held]) ** 2).sum() - ((pred1 / se[held]) ** 2).sum())
        X = np.column_stack([J[:, own], s])
        chi2_held = _prediction_chi2(pred1, se[held], X[keep] / se[keep, None], X[held])
        limit = float(stats.chi2.ppf(1 - alpha, max(int(held.sum()) - int(nuis.sum()), 1)))
        held_ok = held_gain > 0 or chi2_held <= limit
    reasons = []
    if d_aic < AIC_GAIN:
        reasons.append(f"dAIC {d_aic:.1f} < {AIC_GAIN:g}")
    if share < FLAGGED_SHARE:
        reasons.append(f"only {100 * share:.0f} % of its gain in the flagged segments")
    if not held_ok:
        reasons.append(f"it predicts the held-out test worse than the baseline ({-held_gain:+.1f} chi2) "
                       f"and outside its noise (prediction chi2 {chi2_held:.1f})")
    return Candidate(name, fit, d_aic, share, held_gain, chi2_held, limit, not reasons,
                     "; ".join(reasons) if reasons else "passes every criterion")


def d_aic_bound(residual, se, baseline_sensitivity, baseline_lower, baseline_upper, signature, known,
                base_chi2: float) -> float:
    """The most dAIC a candidate can score while its signature is known only on the segments `known`
    (a mask): its full chi2 is at least its best fit on those segments alone, since the others'
    contributions are >= 0 whatever their signature, so dAIC <= chi2_baseline - min chi2_known - 2."""
    k = np.asarray(known, bool)
    r, se = np.asarray(residual, float)[k], np.asarray(se, float)[k]
    J = np.asarray(baseline_sensitivity, float).reshape(k.size, -1)[k]
    return float(base_chi2 - _fit(r, se, J, baseline_lower, baseline_upper, np.asarray(signature, float)[k]).chi2
                 - 2.0)


def can_change_verdict(bound: float, best_accepted: float | None) -> bool:
    """Whether a candidate whose dAIC is at most `bound` could change decide's verdict: it must be
    able to pass rule 3 (dAIC >= AIC_GAIN) and to beat or tie (rule 4, within TIE_AIC) the best
    accepted candidate so far. A candidate that cannot is not accepted as top or as a rival in any
    case, so leaving it out leaves the verdict, the name and a tie's partner as they are."""
    if bound < AIC_GAIN:
        return False
    return best_accepted is None or best_accepted - bound < TIE_AIC


def signatures_that_matter(residual, se, names, *, first: dict, rest: dict, known, baseline_sensitivity,
                           baseline_lower, baseline_upper, **common) -> tuple[dict, dict]:
    """Branch and bound over the dear part of the signatures. first: {mechanism: signature} known
    on the segments `known` (complete for a mechanism acting on nothing else); rest: {mechanism:
    callable returning its full signature} for those acting on other segments too. Candidates of
    `rest` are completed in order of their dAIC bound while can_change_verdict holds for them.
    Returns ({mechanism: signature} to decide on, {left out: (its bound, the best accepted dAIC
    then, or None)}): decide on the first gives the verdict, name and tie partner decide on every
    completed signature would."""
    args = dict(baseline_sensitivity=baseline_sensitivity, baseline_lower=baseline_lower,
                baseline_upper=baseline_upper, **common)
    sigs = {m: v for m, v in first.items() if m not in rest}

    def best_accepted():
        ok = [c.d_aic for c in decide(residual, se, names, signatures=sigs, **args).candidates if c.accepted] \
            if sigs else []
        return max(ok) if ok else None

    base_chi2 = decide(residual, se, names, signatures={}, **args).baseline.chi2
    bounds = {m: d_aic_bound(residual, se, baseline_sensitivity, baseline_lower, baseline_upper, first[m], known,
                             base_chi2) for m in rest}
    left_out, best = {}, best_accepted()
    for m in sorted(rest, key=lambda x: -bounds[x]):
        if can_change_verdict(bounds[m], best):
            sigs[m] = np.asarray(rest[m](), float)
            best = best_accepted()
        else:
            left_out[m] = (bounds[m], best)
    return sigs, left_out


def standard_errors(se, J, s=None) -> np.ndarray:
    """Standard errors of the fitted coded steps (baseline parameters, then the strength when s is
    given) from the unbounded weighted least-squares covariance (X'WX)^-1: the refit's intervals."""
    se = np.asarray(se, float)
    X = np.asarray(J, float).reshape(se.size, -1)
    if s is not None:
        X = np.column_stack([X, np.asarray(s, float)])
    cov = np.linalg.pinv((X / se[:, None]).T @ (X / se[:, None]))
    out = np.sqrt(np.clip(np.diag(cov), 0, None))
    out[~(np.abs(X) > 0).any(axis=0)] = np.inf  # a column that moves nothing: not identified, not exact
    return out


def _prediction_chi2(e, se_held, X_fit_weighted, X_held) -> float:
    """e' S^-1 e for held-out prediction errors e: S = their noise plus the refit's own parameter
    uncertainty carried to them, X_held (X'WX)^-1 X_held' (the unbounded least-squares covariance).
    Without the second term a correct model fitted to a dozen segments fails its held-out test far
    more often than alpha (seen on the synthetic library: 6 of 50 draws)."""
    cov = np.linalg.pinv(X_fit_weighted.T @ X_fit_weighted)
    S = np.diag(se_held ** 2) + X_held @ cov @ X_held.T
    return float(e @ np.linalg.solve(S, e))

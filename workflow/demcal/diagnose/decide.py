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
   When the signatures' own standard errors are given (each is a paired difference of a few seeds),
   the best is also compared with every other accepted candidate on `TIE_DRAWS` draws of both
   signatures from their sampling distributions: unless it scores the lower chi2 in at least
   `TIE_WINS` (95 %) of them against every rival, it is a tie with the rival that wins most often
   (docs/diagnosis.md, "A tie rule that weighs the signatures' own noise").
5. Accepted none while rule 1 did not hold: **unexplained** (a mismatch no mechanism in the library
   explains).
The refit here is linear in the signatures; demcal.diagnose.diagnosis confirms it by re-simulating
at the refitted setting.
"""
from __future__ import annotations

import zlib
from dataclasses import dataclass, field

import numpy as np
from scipy import stats
from scipy.optimize import lsq_linear

from demcal.errors import UserError

AIC_GAIN = 10.0
FLAGGED_SHARE = 0.5
TIE_AIC = 2.0
# rule 4's second half: draws of each signature from its paired standard error, and the share of
# them the best must win against every rival to be named (a fixed seed: same inputs, same verdict)
TIE_DRAWS = 200
TIE_WINS = 0.95
TIE_SEED = 20261224
# recorded in diagnosis.json: a verdict made under another rule is made again by the benchmark
RULE = "rule 4 with the signatures' noise (best wins 95 % of 200 draws), since 2026-12-24"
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
    # share of TIE_DRAWS draws of the signatures in which the best accepted candidate scores the
    # lower chi2 than this one (None: not compared: no signature errors given, or it is the best)
    best_wins: float | None = None


@dataclass
class Decision:
    verdict: str
    mechanism: str | None       # a mechanism's name, "unexplained", or None
    chi2_before: float
    baseline: Fit
    candidates: list[Candidate] = field(default_factory=list)
    separating_segment: str | None = None
    summary: str = ""
    # a tie made by the draws alone: (mechanism, segment index) of its noisiest signature value on a
    # flagged segment, the one more seeds would sharpen most (diagnosis.settle_ties); else None
    noisiest: tuple[str, int] | None = None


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
           signatures: dict, flagged, held_out=None, alpha: float = 0.05,
           signature_se: dict | None = None) -> Decision:
    """residual, se, names, flagged: per segment; baseline_sensitivity (n x p) with the bounds of
    the coded step each parameter may take; signatures: {mechanism: (n,) per unit strength};
    held_out: boolean mask of the segments of one test kept out of a second refit; signature_se:
    {mechanism: (n,) standard errors of its signature} (rule 4's draws; None: rule 4 on dAIC alone)."""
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
    if signature_se is not None:
        fit = dict(r=r, se=se, J=J, lower=baseline_lower, upper=baseline_upper)
        top_chi2 = drawn_chi2(signature_draws(top.name, signatures[top.name], signature_se.get(top.name)), **fit)
        for c in accepted[1:]:
            c.best_wins = win_share(top_chi2, drawn_chi2(
                signature_draws(c.name, signatures[c.name], signature_se.get(c.name)), **fit))
    rivals = [c for c in accepted[1:]
              if top.d_aic - c.d_aic < TIE_AIC or (c.best_wins is not None and c.best_wins < TIE_WINS)]
    if rivals:
        # the partner: the rival that beats the best most often in the draws, else the closest in dAIC
        other = min(rivals, key=lambda c: (1.0 if c.best_wins is None else c.best_wins, top.d_aic - c.d_aic))
        gap = np.abs(signatures[top.name] * top.fit.strength - signatures[other.name] * other.fit.strength) / se
        dec.verdict, dec.mechanism, dec.separating_segment = TIE, None, names[int(np.argmax(gap))]
        noisy = ("" if other.best_wins is None else
                 f"; {top.name} scores the better fit in {100 * other.best_wins:.0f} % of {TIE_DRAWS} draws of the "
                 f"signatures from their seed noise (naming needs {100 * TIE_WINS:.0f} %)")
        if other.best_wins is not None and top.d_aic - other.d_aic >= TIE_AIC:
            worst = noisiest(signatures, signature_se, (top.name, other.name), flagged)
            if worst is not None:
                share, m, k = worst
                dec.noisiest = (m, k)
                noisy += (f"; the noisiest signature value is {m}'s at {names[k]} (its se {100 * share:.0f} % of it): "
                          f"more seeds of that signature may settle it without a new recording")
        dec.summary = (f"A tie: {top.name} (dAIC {top.d_aic:.1f}) and {other.name} ({other.d_aic:.1f}) explain the "
                       f"misfit alike{noisy}; the segment that separates them most is {dec.separating_segment}: "
                       f"record it (or more replicates of it) to decide.")
        return dec
    dec.verdict, dec.mechanism = NAMED, top.name
    compared = [c for c in accepted[1:] if c.best_wins is not None]
    dec.summary = (f"The model leaves out {top.name}: at strength {top.fit.strength:.2f} of its range it lowers "
                   f"chi2 from {base.chi2:.1f} to {top.fit.chi2:.1f} (dAIC {top.d_aic:.1f}), "
                   f"{100 * top.flagged_share:.0f} % of the gain in the flagged segments"
                   + ("" if top.held_out_gain is None else
                      f", and it improves the held-out test's prediction by {top.held_out_gain:.1f} in chi2"
                      if top.held_out_gain > 0 else
                      f", and it predicts the held-out test within its noise (prediction chi2 {top.held_out_chi2:.1f} "
                      f"<= {top.held_out_limit:.1f}; no better than the baseline there, which it does not act on "
                      f"or only slightly)")
                   + (f"; it fits better than every other accepted candidate in at least "
                      f"{100 * min(c.best_wins for c in compared):.0f} % of {TIE_DRAWS} draws of the signatures from "
                      f"their seed noise" if compared else "") + ".")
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


def noisiest(signatures, signature_se, pair, flagged) -> tuple[float, str, int] | None:
    """When the draws alone make the tie: (share, mechanism, segment index) of the signature value,
    on a flagged segment, whose seed noise is the largest share of it (more seeds of that signature
    may settle the tie without a new recording); None when no such value has any noise."""
    best = None
    for m in pair:
        s = np.asarray(signatures[m], float)
        e = np.nan_to_num(np.asarray(signature_se.get(m, np.zeros_like(s)), float))
        for k in np.flatnonzero(np.asarray(flagged, bool) & (s != 0)):
            share = float(e[k] / abs(s[k]))
            if best is None or share > best[0]:
                best = (share, m, int(k))
    return None if best is None or best[0] <= 0 else best


def signature_draws(name: str, signature, signature_se) -> np.ndarray:
    """TIE_DRAWS x n draws of one signature from independent normal errors per segment. Each
    mechanism draws from its own stream (seeded by its name), so its draws are the same whichever
    other candidates are compared and whichever segments are known. Independence between
    mechanisms ignores that their paired differences share the baseline's runs, which, if anything,
    makes two signatures look less alike and ties likelier."""
    s = np.asarray(signature, float)
    e = np.zeros(s.size) if signature_se is None else np.nan_to_num(np.asarray(signature_se, float))
    z = np.random.default_rng([TIE_SEED, zlib.crc32(name.encode())]).standard_normal((TIE_DRAWS, s.size))
    return s[None, :] + e[None, :] * z


def drawn_chi2(draws, r, se, J, lower, upper, known=None) -> np.ndarray:
    """chi2 of the candidate refit for every drawn signature (on the segments `known` only, when
    given: the bound's fit, as in d_aic_bound)."""
    k = np.ones(np.asarray(r).size, bool) if known is None else np.asarray(known, bool)
    r, se, J = np.asarray(r, float)[k], np.asarray(se, float)[k], np.asarray(J, float).reshape(k.size, -1)[k]
    return np.array([_fit(r, se, J, lower, upper, d[k]).chi2 for d in draws])


def win_share(chi2_best, chi2_rival) -> float:
    """Share of draws in which the best scores the lower chi2 (equal counts half)."""
    a, b = np.asarray(chi2_best), np.asarray(chi2_rival)
    return float(np.mean((a < b) + 0.5 * (a == b)))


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


def can_change_verdict(bound: float, best_accepted: float | None, best_wins: float | None = None) -> bool:
    """Whether a candidate whose dAIC is at most `bound` could change decide's verdict: it must be
    able to pass rule 3 (dAIC >= AIC_GAIN) and to beat or tie (rule 4) the best accepted candidate
    so far: within TIE_AIC of it, or beating it in more than 1 - TIE_WINS of the signature draws
    (best_wins: the share of draws in which the best's dAIC exceeds the candidate's bound, which is
    at most the share it beats the candidate by). A candidate that cannot is not accepted as top or
    as a rival in any case, so leaving it out leaves the verdict, the name and a tie's partner as
    they are."""
    if bound < AIC_GAIN:
        return False
    if best_accepted is None:
        return True
    return best_accepted - bound < TIE_AIC or (best_wins is not None and best_wins < TIE_WINS)


def signatures_that_matter(residual, se, names, *, first: dict, rest: dict, known, baseline_sensitivity,
                           baseline_lower, baseline_upper, first_se: dict | None = None,
                           **common) -> tuple[dict, dict | None, dict]:
    """Branch and bound over the dear part of the signatures. first: {mechanism: signature} known
    on the segments `known` (complete for a mechanism acting on nothing else), first_se its
    standard errors (None: rule 4 on dAIC alone); rest: {mechanism: callable returning its full
    (signature, standard errors or None)} for those acting on other segments too. Candidates of
    `rest` are completed in order of their dAIC bound while can_change_verdict holds for them.
    Returns ({mechanism: signature} to decide on, their standard errors or None, {left out: (its
    bound, the best accepted dAIC then, or None)}): decide on the first two gives the verdict, name
    and tie partner decide on every completed signature would.

    Exact for rule 4's draws too: a mechanism's draws on the known segments are the same numbers
    whether or not the rest of it is known (signature_draws), and on every draw its full chi2 is at
    least its known-segment chi2, so its drawn dAIC is at most its drawn bound: the best beats it in
    at least the share of draws in which the best's drawn dAIC exceeds that bound."""
    args = dict(baseline_sensitivity=baseline_sensitivity, baseline_lower=baseline_lower,
                baseline_upper=baseline_upper, **common)
    sigs = {m: v for m, v in first.items() if m not in rest}
    ses = None if first_se is None else {m: v for m, v in first_se.items() if m not in rest}
    fit = dict(r=residual, se=se, J=np.asarray(baseline_sensitivity, float).reshape(np.asarray(residual).size, -1),
               lower=baseline_lower, upper=baseline_upper)

    def best_accepted():
        # point estimates only: rule 3 and the best's dAIC do not depend on the draws
        ok = [c for c in decide(residual, se, names, signatures=sigs, **args).candidates if c.accepted] \
            if sigs else []
        return max(ok, key=lambda c: c.d_aic) if ok else None

    def wins_over_bound(best, m):
        if ses is None or best is None:
            return None
        best_chi2 = drawn_chi2(signature_draws(best.name, sigs[best.name], ses.get(best.name)), **fit)
        bound_chi2 = drawn_chi2(signature_draws(m, first[m], first_se.get(m)), **fit, known=known)
        return win_share(best_chi2, bound_chi2)

    base_chi2 = decide(residual, se, names, signatures={}, **args).baseline.chi2
    bounds = {m: d_aic_bound(residual, se, baseline_sensitivity, baseline_lower, baseline_upper, first[m], known,
                             base_chi2) for m in rest}
    left_out, best = {}, best_accepted()
    for m in sorted(rest, key=lambda x: -bounds[x]):
        top = None if best is None else best.d_aic
        if can_change_verdict(bounds[m], top, None if bounds[m] < AIC_GAIN else wins_over_bound(best, m)):
            full, full_se = rest[m]()
            sigs[m] = np.asarray(full, float)
            if ses is not None:
                ses[m] = np.zeros(sigs[m].size) if full_se is None else np.asarray(full_se, float)
            best = best_accepted()
        else:
            left_out[m] = (bounds[m], top)
    return sigs, ses, left_out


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

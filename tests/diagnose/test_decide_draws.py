"""Rule 4's second half (demcal.diagnose.decide, docs/diagnosis.md "A tie rule that weighs the
signatures' own noise"): a measured signature is a paired difference of a few seeds, so the best
candidate is named only if it fits better in at least TIE_WINS of TIE_DRAWS draws of the signatures
from their standard errors; otherwise a tie with the rival that wins most often. Pure statistics."""
from __future__ import annotations

import numpy as np

from demcal.diagnose.decide import NAMED, TIE, TIE_AIC, TIE_DRAWS, TIE_WINS, decide, signatures_that_matter

from .test_decide import LOWER, NAMES, N, P, UPPER, held_mask, library
from .test_signatures_that_matter import KNOWN, ON_BOTH, case

TRUE, RIVAL = "capillary_bridges", "hold_relaxation"


def two_candidates(margin_noise: float):
    """Two signatures alike on the one segment that carries the residual, apart elsewhere by a
    little: the best leads by more than TIE_AIC on point estimates."""
    n = 8
    se = np.ones(n)
    a = np.array([20.0, 2.0, 0, 0, 0, 0, 0, 0])
    b = np.array([20.0, 0, 0, 0, 0, 0, 0, 0])
    r = a * 0.9 + np.array([0.1, -0.1, 0.2, -0.2, 0.1, 0.0, -0.1, 0.1])
    sse = {"x": np.abs(a) * margin_noise + 0.5 * margin_noise * (a != 0),
           "y": np.abs(b) * margin_noise + 0.5 * margin_noise * (b != 0)}
    kw = dict(baseline_sensitivity=np.zeros((n, 0)), baseline_lower=[], baseline_upper=[],
              signatures={"x": a, "y": b}, flagged=np.arange(n) < 2)
    return r, se, [f"s{i}" for i in range(n)], kw, sse


def test_a_lead_within_the_signatures_noise_is_a_tie_and_a_precise_one_is_named():
    r, se, names, kw, sse = two_candidates(0.3)
    plain = decide(r, se, names, **kw)
    assert plain.verdict == NAMED and plain.mechanism == "x"
    assert plain.candidates[0].d_aic - plain.candidates[1].d_aic > TIE_AIC  # rule 4 on dAIC alone names it
    noisy = decide(r, se, names, signature_se=sse, **kw)
    assert noisy.verdict == TIE and noisy.mechanism is None, noisy.summary
    rival = next(c for c in noisy.candidates if c.name == "y")
    assert rival.best_wins < TIE_WINS and f"of {TIE_DRAWS} draws" in noisy.summary
    assert noisy.separating_segment == "s1"  # the segment where the two differ
    assert "more seeds of that signature" in noisy.summary  # the draws, not the dAIC margin, made it
    _, _, _, _, tiny = two_candidates(1e-6)
    precise = decide(r, se, names, signature_se=tiny, **kw)
    assert precise.verdict == NAMED and precise.mechanism == "x", precise.summary
    assert next(c for c in precise.candidates if c.name == "y").best_wins == 1.0


def test_the_draws_are_the_same_on_every_call():
    r, se, names, kw, sse = two_candidates(0.3)
    one = [c.best_wins for c in decide(r, se, names, signature_se=sse, **kw).candidates]
    two = [c.best_wins for c in decide(r, se, names, signature_se=sse, **kw).candidates]
    assert one == two and one[1] is not None


def rival_sharing_case(rng, noise: float):
    """(se, J, true signatures, their se, residual): the true mechanism at 0.6 of its signature, a
    rival sharing its largest segment, signature errors `noise` x (0.25 of the value + 0.3 of the
    segment noise)."""
    se, J, sigs = library(rng)
    big = int(np.argmax(np.abs(sigs[TRUE])))
    sigs[RIVAL][big] = sigs[TRUE][big] * rng.uniform(0.8, 1.2)
    sse = {m: noise * (0.25 * np.abs(s) + 0.3 * se * (s != 0)) for m, s in sigs.items()}
    r = J @ rng.uniform(-0.5, 0.5, P) + 0.6 * sigs[TRUE] + rng.normal(0.0, se)
    return se, J, sigs, sse, r


def mimic(draw: int, use_se: bool):
    """A hidden mechanism whose signature is known only through a noisy paired difference, and a
    rival that shares its largest segment (as hold relaxation shares the hold decay with capillary
    bridges): the measured signatures are the true ones plus their own sampling error."""
    rng = np.random.default_rng(7000 + draw)
    se, J, sigs, sse, r = rival_sharing_case(rng, 1.0)
    measured = {m: s + rng.normal(0.0, sse[m]) for m, s in sigs.items()}
    return decide(r, se, NAMES, baseline_sensitivity=J, baseline_lower=LOWER, baseline_upper=UPPER,
                  signatures=measured, flagged=np.abs(r / se) > 2.5, held_out=held_mask(),
                  signature_se=sse if use_se else None)


def test_noisy_signatures_name_the_wrong_mechanism_less_often():
    counts = {}
    for use_se in (False, True):
        right = wrong = 0
        for draw in range(150):
            d = mimic(draw, use_se)
            right += d.verdict == NAMED and d.mechanism == TRUE
            wrong += d.verdict == NAMED and d.mechanism != TRUE
        counts[use_se] = (right, wrong)
    # measured on these draws (2026-12-24): dAIC alone 132 right, 2 wrong; with the draws 129 right,
    # 0 wrong, 5 ties. Not vacuous: the plain rule does name wrong here, and the draws do not tie
    # everything away
    assert counts[False][1] >= 2, counts
    assert counts[True][1] < counts[False][1] and counts[True][1] <= 1, counts
    assert counts[True][0] >= 120, counts


def test_the_bound_with_draws_gives_the_verdict_every_signature_gives():
    left_total = ties = 0
    for draw in range(200):
        r, se, sigs, common = case(draw)
        sse = {m: 0.25 * np.abs(s) + 0.3 * se * (s != 0) for m, s in sigs.items()}
        full = decide(r, se, NAMES, signatures=sigs, signature_se=sse, **common)
        if full.verdict not in ("named", "tie", "unexplained"):
            continue
        first = {m: np.where(KNOWN, s, 0.0) if m in ON_BOTH else s for m, s in sigs.items()}
        first_se = {m: np.where(KNOWN, e, 0.0) if m in ON_BOTH else e for m, e in sse.items()}
        rest = {m: (lambda m=m: (sigs[m], sse[m])) for m in ON_BOTH}
        chosen, ses, left = signatures_that_matter(r, se, NAMES, first=first, first_se=first_se, rest=rest,
                                                   known=KNOWN, **common)
        part = decide(r, se, NAMES, signatures=chosen, signature_se=ses, **common)
        assert (part.verdict, part.mechanism, part.separating_segment) == \
               (full.verdict, full.mechanism, full.separating_segment), (draw, full.summary, part.summary)
        left_total += len(left)
        ties += full.verdict == TIE
    # not vacuous: 16 ties and 92 dear signatures left out on these draws (2026-12-24)
    assert ties >= 5 and left_total >= 30, (ties, left_total)

"""Signatures only where they can change the verdict (decide.d_aic_bound, signatures_that_matter):
the bound from a part of the segments is never below the full dAIC, and completing only the
candidates that can still win or tie gives decide's verdict, name and tie partner on every draw
(hidden mechanisms, ties, noise, effects outside the library) while leaving some out."""
from __future__ import annotations

import numpy as np
import pytest

from demcal.diagnose.decide import TIE, d_aic_bound, decide, signatures_that_matter

from .test_decide import LOWER, MECHS, NAMES, N, P, UPPER, held_mask, library

KNOWN = np.arange(N) < 8  # the "flagged tests'" segments; the others stand for the pile's
ON_BOTH = {"capillary_bridges", "consolidation_adhesion", "particle_shape", "agglomerates"}  # act on both


def case(draw):
    """Residuals of one draw: a hidden mechanism (most draws), a near-tie, noise or an alien effect."""
    rng = np.random.default_rng(4000 + draw)
    se, J, sigs = library(rng)
    kind = draw % 4
    r = J @ rng.uniform(-0.5, 0.5, P) + rng.normal(0.0, se)
    if kind == 0:
        r = r + rng.uniform(0.3, 1.0) * sigs[MECHS[draw % len(MECHS)]]
    elif kind == 1:  # two candidates alike outside one segment: a tie or a near one
        sigs["consolidation_adhesion"] = sigs["capillary_bridges"].copy()
        sigs["consolidation_adhesion"][draw % N] += rng.uniform(0.5, 4.0) * se[draw % N]
        r = r + 0.7 * sigs["capillary_bridges"]
    elif kind == 2:
        r = r + rng.normal(0.0, 6.0, N) * se * (rng.random(N) < 0.3)  # outside the library
    flagged = np.abs(r / se) > 2.5
    flagged[~KNOWN] = False  # only the first test is flagged, as when only the mat differs
    common = dict(baseline_sensitivity=J, baseline_lower=LOWER, baseline_upper=UPPER, flagged=flagged,
                  held_out=held_mask(), alpha=0.05)
    return r, se, sigs, common


def test_the_bound_is_never_below_the_full_d_aic():
    for draw in range(120):
        r, se, sigs, common = case(draw)
        d = decide(r, se, NAMES, signatures=sigs, **common)
        for c in d.candidates:
            b = d_aic_bound(r, se, common["baseline_sensitivity"], LOWER, UPPER, sigs[c.name], KNOWN, d.baseline.chi2)
            assert b >= c.d_aic - 1e-7, (draw, c.name, b, c.d_aic)


def test_the_verdict_is_the_one_every_signature_gives_and_dear_ones_are_left_out():
    left_total = completed = ties = named = 0
    for draw in range(200):
        r, se, sigs, common = case(draw)
        full = decide(r, se, NAMES, signatures=sigs, **common)
        if full.verdict not in ("named", "tie", "unexplained"):
            continue
        calls = []
        first = {m: np.where(KNOWN, s, 0.0) if m in ON_BOTH else s for m, s in sigs.items()}
        rest = {m: (lambda m=m: calls.append(m) or (sigs[m], None)) for m in ON_BOTH}
        chosen, ses, left = signatures_that_matter(r, se, NAMES, first=first, rest=rest, known=KNOWN, **common)
        assert ses is None
        part = decide(r, se, NAMES, signatures=chosen, **common)
        assert (part.verdict, part.mechanism, part.separating_segment) == \
               (full.verdict, full.mechanism, full.separating_segment), (draw, full.summary, part.summary)
        assert set(calls) == set(chosen) & ON_BOTH and not set(calls) & set(left)
        left_total += len(left)
        completed += len(calls)
        ties += full.verdict == TIE
        named += full.verdict == "named"
    # not vacuous: decisive draws of every kind, and dear signatures left out on many of them (108 of
    # 580 on these draws, whose random signatures often fit the flagged segments alike)
    assert named >= 20 and ties >= 5 and left_total >= 40, (named, ties, left_total, completed)


@pytest.mark.parametrize("bound,best,expected", [(9.9, None, False), (10.0, None, True), (50.0, 51.9, True),
                                                 (50.0, 52.0, False), (60.0, 52.0, True)])
def test_can_change_verdict_follows_rules_3_and_4(bound, best, expected):
    from demcal.diagnose.decide import can_change_verdict
    assert can_change_verdict(bound, best) is expected

"""Rule 5 (demcal.diagnose.settle, docs/diagnosis.md "Settling a tie the draws made"): a tie made by
the signature draws re-measures the noisiest signature at twice the seeds and decides again; a tie
within TIE_AIC is left alone; a signature is never re-measured twice; at most SETTLE_ROUNDS rounds.
Pure statistics: "measuring at more seeds" is drawing the signature's error again, as the paired
differences of twice the seeds would give it."""
from __future__ import annotations

import numpy as np

from demcal.diagnose.decide import NAMED, TIE, TIE_AIC, decide
from demcal.diagnose.settle import SETTLE_ROUNDS, SETTLE_SEEDS_FACTOR, settle_ties

from .test_decide import LOWER, NAMES, N, UPPER, held_mask
from .test_decide_draws import TRUE, rival_sharing_case, two_candidates


def kind_of(k: int) -> str:
    return "bending" if k < N // 2 else "repose"


def decider(r, se, names, kw):
    return lambda sigs, ses: decide(r, se, names, **{**kw, "signatures": sigs}, signature_se=ses)


def test_a_tie_the_draws_made_is_measured_again_and_decided_on_the_sharper_signature():
    r, se, names, kw, sse = two_candidates(0.3)
    again = decider(r, se, names, kw)
    tie = again(kw["signatures"], sse)
    assert tie.verdict == TIE and tie.noisiest is not None, tie.summary
    m, k = tie.noisiest
    asked = []

    def measure(more):
        asked.append(more)
        # twice the seeds of the same signature: here its value unchanged and its error 100 x smaller
        return kw["signatures"], {x: e / 100 if (x, kind_of(k)) in more else e for x, e in sse.items()}

    dec, sigs, ses, rounds, more = settle_ties(tie, kw["signatures"], sse, kind_of=kind_of, measure=measure,
                                               decide_again=again, log=lambda s: None)
    assert asked == [frozenset({(m, kind_of(k))})] and more == asked[0]
    assert dec.verdict == NAMED and dec.mechanism == "x", dec.summary
    assert len(rounds) == 1 and rounds[0]["mechanism"] == m and rounds[0]["seeds_factor"] == SETTLE_SEEDS_FACTOR
    assert rounds[0]["before"]["verdict"] == TIE and rounds[0]["after"]["verdict"] == NAMED
    assert rounds[0]["after"]["se"] < rounds[0]["before"]["se"]


def test_a_tie_within_TIE_AIC_is_not_measured_again():
    n = 4
    r, se = np.array([10.0, 0.2, -0.1, 0.1]), np.ones(n)
    sigs = {"x": np.array([10.0, 0.3, 0, 0]), "y": np.array([10.0, -0.3, 0, 0])}
    kw = dict(baseline_sensitivity=np.zeros((n, 0)), baseline_lower=[], baseline_upper=[],
              signatures=sigs, flagged=np.arange(n) < 1)
    sse = {m: 0.3 * np.abs(s) for m, s in sigs.items()}
    names = [f"s{i}" for i in range(n)]
    tie = decide(r, se, names, signature_se=sse, **kw)
    top, other = [c for c in tie.candidates if c.accepted][:2]
    assert tie.verdict == TIE and top.d_aic - other.d_aic < TIE_AIC and tie.noisiest is None, tie.summary

    def measure(more):
        raise AssertionError("a tie of the residuals' noise is not the signatures' to settle")

    dec, *_, rounds, more = settle_ties(tie, sigs, sse, kind_of=lambda k: "bending", measure=measure,
                                        decide_again=decider(r, se, names, kw), log=lambda s: None)
    assert dec is tie and rounds == [] and more == frozenset()


def test_the_same_signature_is_never_measured_again_and_rounds_are_capped():
    r, se, names, kw, sse = two_candidates(0.3)
    again = decider(r, se, names, kw)
    tie = again(kw["signatures"], sse)
    calls = []

    def unchanged(more):  # more seeds that happen to leave the signature as noisy as before
        calls.append(more)
        return kw["signatures"], sse

    dec, *_, rounds, _ = settle_ties(tie, kw["signatures"], sse, kind_of=kind_of, measure=unchanged,
                                     decide_again=again, log=lambda s: None)
    assert len(calls) == 1 and dec.verdict == TIE and len(rounds) == 1  # the same noisiest: not again

    def moves_on(more):  # each re-measured value comes out precise, so the next noisiest is another one
        calls.append(more)
        return kw["signatures"], {x: e * np.where([(x, kind_of(i)) in more for i in range(e.size)], 1e-3, 1.0)
                                  for x, e in sse.items()}

    calls.clear()
    every_kind = lambda k: f"kind{k}"  # each segment its own test kind: every round picks a new pair
    settle_ties(tie, kw["signatures"], sse, kind_of=every_kind, measure=moves_on, decide_again=again,
                log=lambda s: None)
    assert 1 <= len(calls) <= SETTLE_ROUNDS
    assert len(set(calls)) == len(calls)


def family(draw: int):
    """mimic of test_decide_draws with noisier signatures (twice its error), measured at N seeds;
    re-measured at twice the seeds: the mean of the first seeds' error and as many new seeds', as
    the paired differences of 2N seeds give it (se / sqrt 2)."""
    rng = np.random.default_rng(9100 + draw)
    se, J, sigs, sse, r = rival_sharing_case(rng, 2.0)
    first = {m: rng.normal(0.0, sse[m]) for m in sigs}
    second = {m: rng.normal(0.0, sse[m]) for m in sigs}
    kw = dict(baseline_sensitivity=J, baseline_lower=LOWER, baseline_upper=UPPER, signatures={},
              flagged=np.abs(r / se) > 2.5, held_out=held_mask())
    measured = {m: s + first[m] for m, s in sigs.items()}

    def measure(more):
        sig, err = {}, {}
        for m, s in sigs.items():
            twice = np.array([(m, kind_of(i)) in more for i in range(N)])
            sig[m] = s + np.where(twice, (first[m] + second[m]) / 2, first[m])
            err[m] = np.where(twice, sse[m] / np.sqrt(2), sse[m])
        return sig, err

    again = decider(r, se, NAMES, kw)
    return again(measured, sse), measured, sse, measure, again


def test_more_seeds_turn_ties_into_names_mostly_right_ones():
    before = {"right": 0, "wrong": 0, "tie": 0}
    after = dict(before)
    settled = 0
    for draw in range(120):
        dec, measured, sse, measure, again = family(draw)
        new, *_, rounds, _ = settle_ties(dec, measured, sse, kind_of=kind_of, measure=measure,
                                         decide_again=again, log=lambda s: None)
        settled += bool(rounds)
        for d, tally in ((dec, before), (new, after)):
            if d.verdict == NAMED:
                tally["right" if d.mechanism == TRUE else "wrong"] += 1
            elif d.verdict == TIE:
                tally["tie"] += 1
    # measured on these draws (2026-12-24): before 78 right, 2 wrong, 12 ties; after 84 right,
    # 3 wrong, 5 ties (12 settled); on 200 more draws (docs/diagnosis.md) 17 of 31 ties -> right,
    # 2 -> wrong: a tie is a hard case, and a name made from it is wrong more often than a first
    # name is
    assert settled >= 5, (before, after, settled)       # not vacuous: the rule runs on these draws
    assert after["tie"] < before["tie"], (before, after)
    gained_right, gained_wrong = after["right"] - before["right"], after["wrong"] - before["wrong"]
    assert gained_right > 0 and gained_right >= 3 * gained_wrong, (before, after)

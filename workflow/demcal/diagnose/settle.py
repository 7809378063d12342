"""Rule 5 of the diagnosis: a tie that the signatures' own seed noise made (decide's rule 4 draws) is
settled, where it can be, by measuring the noisiest signature again with more seeds, before the
tie is reported (docs/diagnosis.md, "Settling a tie the draws made", fixed before it was run).

Only the measurement is here; what to measure with and how to decide are the caller's callables,
so the rule is tested on synthetic signatures (tests/diagnose/test_settle.py) and runs unchanged on
YADE's (demcal.diagnose.diagnosis)."""
from __future__ import annotations

from typing import Callable

from demcal.diagnose.decide import TIE, Decision

SETTLE_SEEDS_FACTOR = 2  # the re-measured signature has this many times the diagnosis' seeds
SETTLE_ROUNDS = 2        # at most this many re-measurements before a tie is reported
RULE = (f"rule 5: a tie made by the draws re-measures its noisiest signature at {SETTLE_SEEDS_FACTOR} x the seeds "
        f"(at most {SETTLE_ROUNDS} rounds), since 2026-12-24")  # recorded in diagnosis.json as settle_rule


def settle_ties(dec: Decision, signatures: dict, signature_se: dict, *, kind_of: Callable[[int], str],
                measure: Callable[[frozenset], tuple[dict, dict]],
                decide_again: Callable[[dict, dict], Decision], log=print) -> tuple[Decision, dict, dict, list, frozenset]:
    """dec: the decision on (signatures, signature_se); kind_of(segment index) -> the test kind its
    signature is measured on (repose, bending); measure(more) -> (signatures, signature_se) with
    every (mechanism, kind) in `more` measured at SETTLE_SEEDS_FACTOR times the seeds;
    decide_again(signatures, signature_se) -> a Decision by the same rules 1-4.
    Returns (decision, signatures, signature_se, rounds, more); rounds: one dict per re-measurement."""
    more: frozenset = frozenset()
    rounds: list[dict] = []
    for _ in range(SETTLE_ROUNDS):
        if dec.verdict != TIE or dec.noisiest is None:  # not a tie, or one within TIE_AIC (residual noise)
            break
        m, k = dec.noisiest
        kind = kind_of(k)
        if (m, kind) in more:  # already measured at more seeds: more of the same is not this rule
            break
        more = more | {(m, kind)}
        before = {"verdict": dec.verdict, "mechanism": dec.mechanism, "summary": dec.summary,
                  "signature": float(signatures[m][k]), "se": float(signature_se[m][k])}
        log(f"rule 5: {before['summary'].split(';')[0]}, made by the signature draws; measuring {m}'s {kind} "
            f"signature at {SETTLE_SEEDS_FACTOR} x the seeds before reporting it")
        signatures, signature_se = measure(more)
        dec = decide_again(signatures, signature_se)
        rounds.append({"mechanism": m, "kind": kind, "segment": k, "seeds_factor": SETTLE_SEEDS_FACTOR,
                       "before": before,
                       "after": {"verdict": dec.verdict, "mechanism": dec.mechanism, "summary": dec.summary,
                                 "signature": float(signatures[m][k]), "se": float(signature_se[m][k])}})
        log(f"rule 5: {m}'s signature there {before['signature']:.4g} (se {before['se']:.2g}) -> "
            f"{signatures[m][k]:.4g} (se {signature_se[m][k]:.2g}); verdict {before['verdict']} -> {dec.verdict}"
            + (f" ({dec.mechanism})" if dec.mechanism else ""))
    return dec, signatures, signature_se, rounds, more

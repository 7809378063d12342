"""Locate a mismatch: every segment of every test checked against the combined noise, one
multiple-testing correction over the whole family, and a sentence per flagged segment.

Two tests per segment: the standardised residual (demcal.diagnose.noise: is the segment off as a
whole?) and, where the segment is a stretch of curve, the runs test (demcal.diagnose.runs: is
its shape off?). The correction (Holm by default: family-wise error at alpha; 'fdr_bh' for
Benjamini-Hochberg) runs over all of them together, so the chance that pure noise flags anything
at all stays at alpha however many segments there are. statsmodels does the correction.

The family is the tests that can reach significance in it (Tarone 1990, Biometrics 46: 515-522):
a runs test on n thinned points cannot give a p below 2 / C(n, n // 2) (the two-run arrangement),
0.1 at 6 points, 0.029 at 8, and a test that cannot be rejected at alpha / k in a family of k only
makes every other test's threshold stricter. So k is the smallest count for which no more than k
tests can reach alpha / k, and the correction runs over those (until 2026-12-24 it ran over all:
at `tiny` the 9 runs tests of a full recording, thinned to 3-8 points, could never be flagged and
still made the first of the 25 clear p < 0.002 instead of 0.003 among 16). The smallest
attainable p depends on the point count only, which the thinning sets from the replicates' own
scatter, not from the recorded-minus-simulated difference the tests judge.
"""
from __future__ import annotations

import math

import numpy as np
from statsmodels.stats.multitest import multipletests

from demcal.diagnose.noise import standardised_residual
from demcal.diagnose.runs import MIN_RUN_POINTS, thinned_runs_test
from demcal.diagnose.segments import Segment

RESIDUAL, RUNS = "standardised residual", "runs test"
# which family the correction runs over; recorded in diagnosis.json so that a result made under
# another rule is recognised (benchmarks/diagnosis_twins.py reruns those)
RULE = "Tarone's family, the hold decay from the hold's first and last tenth, since 2026-12-24"
# earlier rules as diagnosis.json recorded them -> what was different, for a table's stale label
EARLIER = {"correction over the tests that can reach significance (Tarone), since 2026-12-24":
           "hold decay from two samples, until 2026-12-24"}


def scalar_segment(test: str, name: str, words: str, unit: str, sim_values, measured) -> Segment:
    """A segment from simulated values and a demcal.recordings.measured.Measured quantity: its
    repeats when they are known, else its mean with the count of repeats behind it."""
    if measured.repeats is not None:
        return Segment(test, name, words, unit, np.asarray(sim_values, float), np.asarray(measured.repeats, float))
    return Segment(test, name, words, unit, np.asarray(sim_values, float), np.array([measured.mean]), rec_n=measured.n)


def _rows(seg: Segment) -> list[dict]:
    base = {"test": seg.test, "segment": seg.name, "unit": seg.unit, "words": seg.words,
            "n_sim": int(len(seg.sim)), "n_rec": int(len(seg.rec))}
    sim, rec = np.asarray(seg.sim, float), np.asarray(seg.rec, float)
    if not (np.isfinite(sim).all() and np.isfinite(rec).all()):
        return [{**base, "test_kind": RESIDUAL, "statistic": math.nan, "p_value": math.nan,
                 "direction": "", "note": "segment undefined for some curve (too few points in it)"}]
    res = standardised_residual(sim, rec, rec_n=seg.rec_n, sim_step=seg.sim_step, rec_step=seg.rec_step)
    direction = seg.up if res.difference > 0 else seg.down if res.difference < 0 else "equal"
    rows = [{**base, "test_kind": RESIDUAL, "statistic": res.statistic, "p_value": res.p_value, "df": res.df,
             "difference": res.difference, "se": res.se, "sim_mean": float(sim.mean()),
             "rec_mean": float(rec.mean()), "direction": direction, "noise": res.noise,
             "sd_sim": float(sim.std(ddof=1)), "sd_rec": float(rec.std(ddof=1)) if rec.size > 1 else None}]
    if seg.sim_curve is not None and seg.rec_curve is not None and seg.sim_curve.shape[1] >= MIN_RUN_POINTS:
        rr = thinned_runs_test(seg.sim_curve, seg.rec_curve)
        rows.append({**base, "test_kind": RUNS, "statistic": float(rr.runs), "p_value": rr.p_value,
                     "expected_runs": rr.expected, "n_points": rr.n_points, "step": rr.step,
                     "direction": "clustered signs" if rr.runs < rr.expected else "no clustering",
                     "noise": f"signs at every {rr.step}. grid point (decorrelated by the seeds)"})
    return rows


def smallest_attainable_p(row: dict) -> float:
    """The smallest p this test could give whatever the data: 0 for a continuous statistic, the
    two-run arrangement's probability for a runs test on n points (at best n // 2 signs of one kind)."""
    if row["test_kind"] != RUNS:
        return 0.0
    n = int(row.get("n_points") or 0)
    return 1.0 if n < 2 else min(1.0, 2.0 / math.comb(n, n // 2))


def testable(floors, alpha: float) -> np.ndarray:
    """Tarone's family: mask of the tests with smallest attainable p <= alpha / k, k the smallest
    count for which at most k tests qualify."""
    floors = np.asarray(floors, float)
    for k in range(1, floors.size + 1):
        inside = floors <= alpha / k
        if inside.sum() <= k:
            return inside
    return np.zeros(floors.size, bool)


def locate(segments: list[Segment], *, alpha: float = 0.05, method: str = "holm") -> list[dict]:
    """One row per test: test, segment, test_kind, statistic, p_value, p_adjusted, flagged,
    direction (and the numbers behind them); in_family False (p_adjusted NaN) for a test that
    cannot reach significance among the others (module docstring)."""
    rows = [r for seg in segments for r in _rows(seg)]
    p = np.array([r["p_value"] for r in rows], float)
    finite = np.isfinite(p)
    floors = np.array([smallest_attainable_p(r) for r in rows], float)
    ok = np.zeros(p.size, bool)
    ok[finite] = testable(floors[finite], alpha)
    adjusted = np.full(p.size, math.nan)
    flagged = np.zeros(p.size, bool)
    if ok.any():
        flagged[ok], adjusted[ok], _, _ = multipletests(p[ok], alpha=alpha, method=method)
    left_out = int((finite & ~ok).sum())
    family = (f"{method}, {int(ok.sum())} tests, alpha {alpha:g}" +
              (f"; {left_out} runs test(s) left out: too few points to reach significance among them (Tarone)"
               if left_out else ""))
    for r, pa, fl, inside, floor in zip(rows, adjusted, flagged, ok, floors):
        r["p_adjusted"] = float(pa)
        r["flagged"] = bool(fl)
        r["in_family"] = bool(inside)
        r["smallest_attainable_p"] = float(floor)
        r["correction"] = family
    return rows


def _fmt(x: float, unit: str) -> str:
    return f"{x:.4g} {unit}" if unit != "1" else f"{x:.4g}"


def sentence(row: dict) -> str:
    """Plain words for one flagged row."""
    where = f"{row['test']}, {row['segment']}"
    if row["test_kind"] == RUNS:
        return (f"{where}: the misfit keeps one sign over long stretches ({int(row['statistic'])} runs in "
                f"{row['n_points']} points where {row['expected_runs']:.1f} are expected; adjusted p = "
                f"{row['p_adjusted']:.3g}): the shape differs there, not only the level.")
    return (f"{where}: the recording is {row['direction']} than the simulation ({row['words']}: recorded "
            f"{_fmt(row['rec_mean'], row['unit'])} vs simulated {_fmt(row['sim_mean'], row['unit'])}, "
            f"{abs(row['statistic']):.2f} standard errors, adjusted p = {row['p_adjusted']:.3g}; noise from "
            f"{row['noise']}).")


def replicates_to_resolve(row: dict, n_tests: int, alpha: float, most: int = 30, power: float = 0.8) -> int | None:
    """Replicates per side (recorded and simulated alike) at which a true difference of this row's
    size, with its spreads as measured, is flagged with probability POWER as the family's smallest p
    (Holm: p x n_tests < alpha; Welch's t, its power from the noncentral t). None when the recorded
    spread is unknown or it needs more than `most`. The difference of a row picked for its small p
    is likely overstated (the winner's curse) and spreads from 3 values are loose: read it as a floor."""
    from scipy import stats
    if row.get("test_kind") != RESIDUAL or row.get("sd_rec") is None or not math.isfinite(row.get("difference", math.nan)):
        return None
    d, vs, vr = abs(row["difference"]), row["sd_sim"] ** 2, row["sd_rec"] ** 2
    for n in range(max(row["n_sim"], row["n_rec"]) + 1, most + 1):
        a, b = vs / n, vr / n
        if a + b <= 0:
            return n
        df = (a + b) ** 2 / (a ** 2 / (n - 1) + b ** 2 / (n - 1))
        crit = stats.t.isf(alpha / n_tests / 2.0, df)
        nc = d / math.sqrt(a + b)
        if stats.nct.sf(crit, df, nc) + stats.nct.cdf(-crit, df, nc) >= power:
            return n
    return None


def nearest_call(rows: list[dict], alpha: float = 0.05, power: float = 0.8) -> str | None:
    """When nothing is flagged: the row nearest to it, if its own p is below alpha, and the
    replicates that would resolve a difference of its size (a recording plan, not evidence)."""
    cands = [r for r in rows if r.get("test_kind") == RESIDUAL and math.isfinite(r.get("p_value", math.nan))
             and r["p_value"] < alpha]
    if not cands:
        return None
    r = min(cands, key=lambda x: x["p_value"])
    k = int(sum(bool(x.get("in_family", math.isfinite(x.get("p_value", math.nan)))) for x in rows))
    n = replicates_to_resolve(r, k, alpha, power=power)
    plan = (f"were the difference as large as measured, {n} recorded replicates and {n} simulated seeds would find "
            f"it with {power:.0%} power; it was picked as the smallest p of {k} tests, so it is likely overstated "
            "and more may be needed" if n else
            f"more than 30 replicates a side would be needed to find it with {power:.0%} power")
    return (f"Nearest to the noise: {r['test']}, {r['segment']} ({r['words']}): recorded "
            f"{_fmt(r['rec_mean'], r['unit'])} vs simulated {_fmt(r['sim_mean'], r['unit'])}, "
            f"{abs(r['statistic']):.1f} standard errors on {r.get('df', math.nan):.1f} degrees of freedom "
            f"(p = {r['p_value']:.2g}; {r['p_adjusted']:.2g} after the correction for {k} tests); {plan}. "
            "This is not a located mismatch: these recordings cannot tell it from noise.")


def summary(rows: list[dict]) -> list[str]:
    """A sentence per flagged row; one sentence saying so when nothing exceeds the noise (and the
    nearest call, with the replicates that would decide it)."""
    out = [sentence(r) for r in rows if r["flagged"]]
    if not out:
        tests = sorted({r["test"] for r in rows})
        out = [f"No segment of {', '.join(tests)} differs beyond the noise ({rows[0]['correction']})."] if rows else []
        near = nearest_call(rows)
        if near:
            out.append(near)
    notes = sorted({r["noise"] for r in rows if r.get("noise", "").startswith("seed noise only")})
    return out + [f"Note: {n}." for n in notes]

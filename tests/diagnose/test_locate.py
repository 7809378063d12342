"""Localisation statistics on synthetic piles and curves: a bias is found where it was put and
nowhere else; pure noise is flagged no more often than the nominal level."""
import numpy as np
import pytest
from scipy import stats

from demcal.diagnose.bending import bending_segments
from demcal.diagnose.compression import compression_segments
from demcal.diagnose.locate import RESIDUAL, RUNS, locate, scalar_segment, summary
from demcal.diagnose.pile import pile_segments
from demcal.recordings.measured import Measured
from tests.diagnose import synthetic as syn

SEEDS, REPS = 6, 3


def flagged(rows):
    return {(r["segment"], r["test_kind"]) for r in rows if r["flagged"]}


def test_crest_bias_is_found_at_the_crest_only():
    rng = np.random.default_rng(1)
    sim = [syn.profile(rng) for _ in range(SEEDS)]
    rec = [syn.profile(rng, crest_bias_m=-0.008) for _ in range(REPS)]  # lab crest 8 mm lower
    rows = locate(pile_segments(sim, rec))
    assert {seg for seg, _ in flagged(rows)} == {"crest"}
    crest = next(r for r in rows if r["segment"] == "crest" and r["test_kind"] == RESIDUAL)
    assert crest["direction"] == "lower" and crest["difference"] < 0
    text = summary(rows)
    assert len(text) == len(flagged(rows)) and "pile, crest: the recording is lower" in text[0]


def test_shape_change_with_zero_mean_is_found_by_the_runs_test():
    rng = np.random.default_rng(2)
    sim = [syn.profile(rng) for _ in range(SEEDS)]
    rec = [syn.profile(rng, flank_wave_m=0.004) for _ in range(REPS)]
    segs = pile_segments(sim, rec)
    everything = locate(segs)
    runs = {r["segment"]: r["p_value"] for r in everything if r["test_kind"] == RUNS}
    assert min(runs, key=runs.get) == "lower flank" and runs["lower flank"] < 0.01
    # alone (2 tests to correct for) it is flagged by its shape; among all 11 tests of the pile
    # the exact runs test on ~14 decorrelated points cannot go below p ~ 0.005: a limit of the
    # segment length over the noise correlation length, said in docs/recordings.md
    rows = locate([s for s in segs if s.name == "lower flank"])
    assert ("lower flank", RUNS) in flagged(rows)


def test_hold_relaxation_is_found_in_the_hold_only():
    rng = np.random.default_rng(3)
    sim = [syn.compression(rng) for _ in range(SEEDS)]
    rec = [syn.compression(rng, decay=0.12) for _ in range(REPS)]  # the lab mat relaxes twice as much
    rows = locate(compression_segments(sim, rec))
    assert {seg for seg, _ in flagged(rows)} == {"force decay during the hold"}
    row = next(r for r in rows if r["flagged"] and r["test_kind"] == RESIDUAL)
    assert row["direction"] == "relaxing more"


def test_post_peak_softening_is_found_after_the_peak_only():
    rng = np.random.default_rng(4)
    sim = [syn.bending(rng) for _ in range(SEEDS)]
    rec = [syn.bending(rng, soft=1.6) for _ in range(REPS)]
    rows = locate(bending_segments(sim, rec))
    assert {seg for seg, _ in flagged(rows)} == {"post-peak softening"}
    row = next(r for r in rows if r["flagged"] and r["test_kind"] == RESIDUAL)
    assert row["direction"] == "softening more steeply"


def test_one_recorded_replicate_uses_seed_noise_and_says_so():
    rng = np.random.default_rng(5)
    segs = bending_segments([syn.bending(rng) for _ in range(SEEDS)], [syn.bending(rng)])
    rows = locate(segs)
    assert all(r["noise"].startswith("seed noise only") for r in rows if r["test_kind"] == RESIDUAL)
    assert any("seed noise only" in s for s in summary(rows))


def test_printed_mean_without_spread():
    """The paper's 51,009 Pa (n unknown) against 5 seeds near 37 kPa: flagged, seed noise only."""
    sim = np.array([36990.0, 38500, 35200, 37800, 36400])
    seg = scalar_segment("bending", "peak", "bending strength", "Pa", sim, Measured(51009.0, None, None, None))
    (row,) = locate([seg])
    assert row["flagged"] and row["direction"] == "higher" and row["df"] == 4
    assert "one recorded value" in row["noise"]


def _false_positive_runs(make, segments, n_draws, seed):
    rng = np.random.default_rng(seed)
    any_flag, residual_rejections, residual_tests = 0, 0, 0
    for _ in range(n_draws):
        rows = locate(segments([make(rng) for _ in range(SEEDS)], [make(rng) for _ in range(REPS)]))
        any_flag += any(r["flagged"] for r in rows)
        res = [r for r in rows if r["test_kind"] == RESIDUAL and np.isfinite(r["p_value"])]
        residual_rejections += sum(r["p_value"] < 0.05 for r in res)
        residual_tests += len(res)
    return any_flag, residual_rejections, residual_tests


@pytest.mark.parametrize("make,segments,n_draws", [
    (syn.profile, pile_segments, 300),
    (syn.compression, compression_segments, 300),
    (syn.bending, bending_segments, 300),
])
def test_pure_noise_is_flagged_within_the_nominal_level(make, segments, n_draws):
    any_flag, rej, n = _false_positive_runs(make, segments, n_draws, seed=10)
    # Holm keeps the family-wise rate at 5 %: the count of draws with any flag must stay within
    # the 99.9 % binomial bound of that rate
    assert any_flag <= stats.binom.ppf(0.999, n_draws, 0.05), any_flag
    # each unadjusted residual test is at its 5 % level (not only conservative): two-sided bound
    # (tests within one draw share noise, hence the generous 99.99 % bound)
    lo, hi = stats.binom.ppf([0.0001, 0.9999], n, 0.05)
    assert rej <= hi, (rej, n)
    assert rej >= 0.4 * lo, (rej, n)


def test_a_near_call_is_named_with_the_replicates_that_would_decide_it():
    """The capillary_bridges-0.8 twin (2026-12-21): the hold decay 9.3 standard errors off, but on
    2.5 Welch df from 3 + 3 values, so not flagged among 25 tests. The summary names it, says it is
    not a located mismatch, and how many replicates a side would resolve a difference that size."""
    from demcal.diagnose.locate import nearest_call, replicates_to_resolve
    sim = np.array([-0.0072, -0.0062, -0.0080])
    rec = np.array([0.0044, 0.0020, 0.0069])
    segs = [scalar_segment("compression", "force decay during the hold", "fraction lost", "1", sim,
                           Measured(float(rec.mean()), 3, float(rec.std(ddof=1)), tuple(rec)))]
    rng = np.random.default_rng(1)
    for i in range(24):  # 24 other segments that agree
        segs.append(scalar_segment("pile", f"s{i}", "x", "m", rng.normal(0, 1, 3),
                                   Measured(0.0, 3, 1.0, tuple(rng.normal(0, 1, 3)))))
    rows = locate(segs)
    assert not any(r["flagged"] for r in rows)
    near = nearest_call(rows)
    assert near and "force decay during the hold" in near and "not a located mismatch" in near
    row = next(r for r in rows if r["segment"] == "force decay during the hold")
    n = replicates_to_resolve(row, 25, 0.05)
    assert n is not None and 3 < n <= 10, n
    assert f"{n} recorded replicates" in near and "likely overstated" in near
    assert near in summary(rows)
    # nothing near: no sentence
    assert nearest_call([r for r in rows if r["segment"] != "force decay during the hold"]) is None


@pytest.mark.parametrize("power", [0.5, 0.8, 0.9])
def test_the_replicates_named_find_a_true_difference_with_the_power_named(power):
    """Welch's t on N draws a side of a true difference of the row's size, with its spreads,
    flagged among 10 tests (Holm's smallest p: p x 10 < 0.05): at the N named at least POWER of
    4000 draws are flagged, at N - 1 fewer (so N is the smallest that does)."""
    from demcal.diagnose.locate import replicates_to_resolve
    row = dict(test_kind=RESIDUAL, sd_rec=1.0, sd_sim=0.5, difference=1.5, n_sim=3, n_rec=3)
    n = replicates_to_resolve(row, 10, 0.05, power=power)
    rng = np.random.default_rng(7)

    def flagged(k):
        p = stats.ttest_ind(rng.normal(1.5, 1.0, (4000, k)), rng.normal(0.0, 0.5, (4000, k)), axis=1,
                            equal_var=False).pvalue
        return float(np.mean(p * 10 < 0.05))
    assert flagged(n) >= power - 0.02, (n, flagged(n))  # 4000 draws: binomial se <= 0.008
    assert flagged(n - 1) < power + 0.02, n


def test_band_cut_on_all_profiles_treats_both_sides_alike():
    """cut_on='all' cuts the bands on the mean of every profile, so swapping the sides swaps the
    values exactly; the committed cut (simulated mean) does not (benchmarks/pile_band_exchange.py
    measures both calibrated under exchange)."""
    rng = np.random.default_rng(7)
    a = [syn.profile(rng) for _ in range(4)]
    b = [syn.profile(rng, crest_bias_m=-0.01) for _ in range(3)]
    bands = ("toe", "lower flank", "upper flank", "crest")
    for cut, same in (("all", True), ("simulated", False)):
        ab = {s.name: s for s in pile_segments(a, b, cut_on=cut)}
        ba = {s.name: s for s in pile_segments(b, a, cut_on=cut)}
        swapped = all(np.allclose(ab[n].sim, ba[n].rec) and np.allclose(ab[n].rec, ba[n].sim) for n in bands)
        assert swapped is same, cut
    with pytest.raises(ValueError, match="cut_on"):
        pile_segments(a, b, cut_on="recorded")


def test_the_family_is_the_tests_that_can_reach_significance():
    """Tarone (1990): a runs test on n points cannot go below 2 / C(n, n // 2); where that is above
    alpha / k it is left out of the family of k, so it no longer tightens every other threshold."""
    from math import comb

    from demcal.diagnose.locate import smallest_attainable_p, testable
    assert smallest_attainable_p({"test_kind": RUNS, "n_points": 6}) == pytest.approx(0.1)
    assert smallest_attainable_p({"test_kind": RUNS, "n_points": 8}) == pytest.approx(2 / 70)
    assert smallest_attainable_p({"test_kind": RUNS, "n_points": 1}) == 1.0
    assert smallest_attainable_p({"test_kind": RESIDUAL}) == 0.0
    # the benchmark's shape at tiny: 16 continuous tests, 9 runs tests on 4-8 points
    floors = [0.0] * 16 + [2 / comb(n, n // 2) for n in (4, 5, 6, 6, 7, 8, 8, 5, 4)]
    inside = testable(floors, 0.05)
    assert inside[:16].all() and not inside[16:].any()
    # a runs test on 14 points (smallest p 0.0006) can reach 0.05 / 17 and stays in
    inside = testable([0.0] * 16 + [2 / comb(14, 7)], 0.05)
    assert inside.all()
    # k is the smallest count that holds: 3 tests whose floor 0.02 clears 0.05 / 2 but not 0.05 / 3
    assert testable([0.02, 0.02, 0.02], 0.05).sum() == 0
    assert testable([0.0, 0.02], 0.05).all()


def test_a_difference_hidden_by_unreachable_runs_tests_is_found():
    """A hold decay at raw p 0.0025 among 16 continuous tests and 9 runs tests on 6 points (which
    can never go below p 0.1): flagged now (0.0025 < 0.05 / 16); Holm over all 25 (the rule until
    2026-12-24) would not have flagged it (0.0025 x 25 > 0.05)."""
    from scipy.optimize import brentq
    from statsmodels.stats.multitest import multipletests

    from demcal.diagnose.locate import smallest_attainable_p
    from demcal.diagnose.noise import standardised_residual
    from demcal.diagnose.segments import Segment
    sim = np.array([-1.0, -0.5, 0.0, 0.0, 0.5, 1.0])
    rec0 = np.array([-1.0, 0.0, 1.0])
    shift = brentq(lambda d: standardised_residual(sim, rec0 + d).p_value - 0.0025, 0.1, 20.0)
    segs = [Segment("compression", "hold decay", "x", "1", sim, rec0 + shift)]
    segs += [Segment("pile", f"scalar {i}", "x", "1", sim, rec0) for i in range(6)]  # agree exactly
    rng = np.random.default_rng(7)
    for i in range(9):  # curve segments: level agrees, 6 independent points for the runs test
        segs.append(Segment("bending", f"curve {i}", "x", "1", sim, rec0,
                            sim_curve=rng.normal(0, 1, (6, 6)), rec_curve=rng.normal(0, 1, (3, 6))))
    rows = locate(segs)
    assert sum(r["test_kind"] == RUNS for r in rows) == 9 and len(rows) == 25
    assert {r["segment"] for r in rows if r["flagged"]} == {"hold decay"}
    runs = [r for r in rows if r["test_kind"] == RUNS]
    assert all(not r["in_family"] and np.isnan(r["p_adjusted"]) for r in runs)
    assert all(smallest_attainable_p(r) >= 0.05 / 16 for r in runs)
    assert "16 tests" in rows[0]["correction"] and "9 runs test(s) left out" in rows[0]["correction"]
    everything = np.array([r["p_value"] for r in rows])
    assert not multipletests(everything, alpha=0.05, method="holm")[0].any()

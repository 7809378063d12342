"""The pooled-line refinement rule on the synthetic truth of test_refine_rule (same model hand-over),
with independent runs (a pile's pour decorrelates the packing): it must reach the target as often as
the one-setting rule promises, rarely verify a setting whose true angle is outside, spend fewer runs,
and stop with the right reason where it cannot."""
from __future__ import annotations

import numpy as np

from demcal.calibrate.line import round_run_files
from demcal.calibrate.refine import (CALIBRATED, NOT_CALIBRATED, REASON_BUDGET, REASON_NOISE, REASON_OUTSIDE,
                                     RefinementRule, run_refinement)
from demcal.calibrate.refine_pooled import PooledLineRule

from .test_refine_rule import TARGET, Simulator, biased_model_rule, truth


def pooled(rng, **kw) -> PooledLineRule:
    base = biased_model_rule(rng, **kw)
    return PooledLineRule(start=base.start, direction=base.direction, model_slope=base.model_slope,
                          target=base.target, tolerance=base.tolerance, max_runs=base.max_runs, max_seeds=base.max_runs)


def independent(rng, sd=4.5, n=400):
    return Simulator(rng, sd_packing=0.0, sd_run=sd, n_seeds=n)


def test_reaches_the_target_in_95_percent_of_200_draws_with_fewer_runs():
    hits = wrong = 0
    runs, runs_one = [], []
    for draw in range(200):
        rng = np.random.default_rng(1000 + draw)
        rule = pooled(rng)
        sim = independent(rng)
        decision, rounds = run_refinement(rule, sim, max_rounds=200)
        assert sim.calls == rule.runs_used(rounds) <= rule.max_runs
        err = abs(truth(rule.setting(decision.position)) - TARGET)
        hits += decision.action == CALIBRATED and err <= rule.tolerance
        wrong += decision.action == CALIBRATED and err > rule.tolerance
        runs.append(sim.calls)
        # the one-setting rule on the same draw (same hand-over, same kind of noise)
        rng = np.random.default_rng(1000 + draw)
        one, sim1 = biased_model_rule(rng), None
        sim1 = independent(rng)
        run_refinement(one, sim1)
        runs_one.append(sim1.calls)
    assert hits >= 190, f"{hits} of 200 draws calibrated within tolerance"
    assert wrong <= 10, f"{wrong} of 200 verified a setting whose true angle is outside (95 % claim)"
    assert np.median(runs) <= 0.75 * np.median(runs_one), (np.median(runs), np.median(runs_one))


def test_rounds_take_new_seeds_and_the_answer_is_a_simulated_setting():
    rng = np.random.default_rng(7)
    rule, sim = pooled(rng), independent(rng)
    decision, rounds = run_refinement(rule, sim, max_rounds=200)
    assert decision.action == CALIBRATED
    assert len(rounds) >= 2 and rounds[0].position == 0.0
    assert decision.position == rounds[-1].position  # verified where it has runs of its own
    assert decision.seed_offset == sum(r.n for r in rounds)
    mean, hw, n_runs, n_settings = decision.interval
    assert abs(mean - TARGET) + hw <= rule.tolerance and n_settings >= 2 and n_runs <= sum(r.n for r in rounds)
    # replaying the rounds' decisions gives back each round's seed offset: seeds never repeat
    offsets = [rule.decide(rounds[:k]).seed_offset for k in range(len(rounds))]
    assert offsets == list(np.cumsum([0] + [r.n for r in rounds[:-1]]))
    files = [f for k, r in enumerate(rounds)
             for f in round_run_files({"point": "p", "n_seeds": r.n, "seed_offset": offsets[k]}, list(range(1, 401)))]
    assert len(files) == len(set(files))


def test_curvature_far_from_target_is_dropped_by_the_lack_of_fit_test():
    # a strongly bent response: the line through the far settings misses; the F test drops them
    rule = PooledLineRule(start=np.zeros(1), direction=np.ones(1), model_slope=10.0, target=TARGET, tolerance=2.0,
                          max_runs=400, max_seeds=400)
    from demcal.calibrate.refine import Round
    rng = np.random.default_rng(3)
    bent = lambda s: TARGET + 20.0 * np.tanh(2.0 * (s - 0.9))  # noqa: E731
    rounds = [Round(s, list(bent(s) + rng.normal(0, 1.0, 12))) for s in (0.0, 0.4, 0.8, 1.0)]
    line = rule.line(rounds, pivot=1.0)
    assert {r.position for r in line.rounds} < {0.0, 0.4, 0.8, 1.0} and 1.0 in {r.position for r in line.rounds}


def test_stops_with_the_right_reason():
    rng = np.random.default_rng(11)
    rule = pooled(rng, target=70.0)
    d, _ = run_refinement(rule, independent(rng), max_rounds=200)
    assert d.action == NOT_CALIBRATED and d.reason.startswith(REASON_OUTSIDE), d.reason

    rng = np.random.default_rng(12)
    rule = pooled(rng, tolerance=1.0)
    d, _ = run_refinement(rule, independent(rng, sd=25.0), max_rounds=200)
    assert d.action == NOT_CALIBRATED and d.reason.startswith(REASON_NOISE), d.reason

    rng = np.random.default_rng(13)
    rule = pooled(rng, max_runs=10)
    d, rounds = run_refinement(rule, independent(rng), max_rounds=200)
    assert d.action == NOT_CALIBRATED and d.reason.startswith(REASON_BUDGET), d.reason
    assert rule.runs_used(rounds) <= 10


def test_a_budget_stop_carries_the_interval_its_reason_quotes():
    """calibration.json's last_round reports the interval the stop was judged on (the line, or
    every run at the last setting), not only the last round's own seeds."""
    from demcal.calibrate.refine import Round
    rule = PooledLineRule(start=np.zeros(1), direction=np.ones(1), model_slope=8.0, target=TARGET,
                          tolerance=2.0, max_runs=14, max_seeds=14)
    # one setting, close to target, two rounds there: the interval does not fit and fewer runs are
    # left than a round needs
    here = [Round(0.0, [36.0, 44.0, 30.0, 41.0, 33.0, 39.0]), Round(0.0, [38.0, 31.0, 45.0, 35.0, 40.0, 34.0])]
    d = rule.decide(here)
    assert d.action == NOT_CALIBRATED and d.reason.startswith(REASON_BUDGET), d.reason
    mean, hw, runs, settings = d.interval
    assert runs == 12 and settings == 1 and f"{mean:.2f} +- {hw:.2f}" in d.reason


def test_same_rounds_same_decision():
    rng = np.random.default_rng(5)
    rule, sim = pooled(rng), independent(rng)
    _, rounds = run_refinement(rule, sim, max_rounds=200)
    assert [rule.decide(rounds[:k]) for k in range(len(rounds) + 1)] == \
           [rule.decide(rounds[:k]) for k in range(len(rounds) + 1)]
    assert isinstance(rule, RefinementRule)  # same geometry, same constructor


def test_close_settings_pool_their_runs_and_far_settings_measure_the_slope():
    """The model's slope is the line's prior: settings close together (their spread of the angle far
    inside the seed noise) share one interval, about that of all their runs at one setting, where the
    last setting's own runs alone would not pass; settings far apart measure the slope themselves."""
    import math
    from demcal.calibrate.refine import Round, t95
    rng = np.random.default_rng(21)
    rule = PooledLineRule(start=np.zeros(1), direction=np.ones(1), model_slope=20.0, target=TARGET, tolerance=2.0,
                          max_runs=400, max_seeds=400)
    true = lambda s: TARGET - 0.6 + 18.0 * s  # noqa: E731  (the 2026-12-21 YADE study: 36.2 deg at s = 0)
    close = [Round(s, list(true(s) + rng.normal(0.0, 6.6, n))) for s, n in ((0.0, 40), (0.02, 16), (0.035, 16))]
    line = rule.line(close, pivot=0.035)
    mean, hw = line.predict(0.035)
    own = t95(16) * math.sqrt(line.s2) / 4.0  # the last setting's 16 runs alone, at the same spread
    assert hw < 0.62 * own  # 72 runs' worth of interval, not 16
    everything = Round(0.035, [a for r in close for a in r.angles])
    assert hw < 1.2 * everything.half_width  # the prior's slope uncertainty costs little this close
    far = [Round(s, list(true(s) + rng.normal(0.0, 1.0, 12))) for s in (-0.5, 0.0, 0.5)]
    b = float(rule.line(far, pivot=0.5).beta[1])
    assert abs(b - 18.0) < 1.5, b  # the data's slope (18), not the prior's (20)


def test_a_wrong_signed_model_direction_is_overturned_by_the_runs():
    """The hand-over's direction reversed, its slope kept (the model says the angle rises where it
    falls): before a significant contrary slope could steer, the walk ran away from the target in
    100 of 100 draws (3000-3099: budget spent or 'target outside the box'); now 94 calibrated within
    tolerance (median 73 runs) and the same 100 draws with the right sign are unchanged."""
    hits = 0
    for draw in range(40):
        rng = np.random.default_rng(3000 + draw)
        base = biased_model_rule(rng)
        rule = PooledLineRule(start=base.start, direction=-base.direction, model_slope=base.model_slope,
                              target=base.target, tolerance=base.tolerance, max_runs=base.max_runs,
                              max_seeds=base.max_runs)
        decision, rounds = run_refinement(rule, independent(rng), max_rounds=200)
        hits += decision.action == CALIBRATED and abs(truth(rule.setting(decision.position)) - TARGET) <= rule.tolerance
    assert hits >= 34, f"{hits} of 40 draws calibrated within tolerance"

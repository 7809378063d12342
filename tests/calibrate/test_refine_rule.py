"""The refinement rule on a synthetic noisy response with a known truth: a smooth function of three
coded factors plus the seed-to-seed noise measured at tiny/quick (sd ~4.5 deg: a packing effect
shared by every setting of one seed, the common random number, and a run's own scatter)."""
from __future__ import annotations

import numpy as np
import pytest

from demcal.calibrate.refine import (CALIBRATED, NOT_CALIBRATED, REASON_BUDGET, REASON_NOISE, REASON_OUTSIDE,
                                     RefinementRule, Round, run_refinement)

TARGET = 37.36


def truth(x):
    x1, x2, x3 = x
    return 30.0 + 12.0 * x1 + 6.0 * x2 - 2.0 * x1 * x2 + 3.0 * x3 ** 2 - 2.0 * x1 ** 2


def gradient(x):
    x1, x2, x3 = x
    return np.array([12.0 - 2.0 * x2 - 4.0 * x1, 6.0 - 2.0 * x1, 6.0 * x3])


class Simulator:
    """Angles of seeds first+1 .. first+n of one list at a setting: truth + packing effect of the seed
    (the same at every setting: the common random number) + own scatter; a (setting, seed) asked
    again gets its earlier angle back (the finished run)."""

    def __init__(self, rng, sd_packing=4.0, sd_run=2.0, n_seeds=400, fn=truth):
        self.rng, self.fn, self.sd_run = rng, fn, sd_run
        self.packing = rng.normal(0.0, sd_packing, n_seeds)
        self.done: dict[tuple, float] = {}
        self.calls = 0

    def __call__(self, x, n, first=0):
        key = tuple(np.round(x, 12))
        out = []
        for i in range(first, first + n):
            if (key, i) not in self.done:
                self.done[(key, i)] = self.fn(x) + self.packing[i] + self.rng.normal(0.0, self.sd_run)
                self.calls += 1
            out.append(self.done[(key, i)])
        return out


def biased_model_rule(rng, tolerance=2.0, max_runs=250, target=TARGET):
    """What a quadratic fitted to one-seed runs hands over: an optimum whose true angle is ~10 deg
    short, a gradient direction up to ~35 deg off and a slope off by a factor 0.5-2."""
    x0 = np.array([-0.3, 0.0, 0.2]) + rng.uniform(-0.15, 0.15, 3)
    g = gradient(x0)
    direction = g + rng.normal(0.0, 0.35 * np.linalg.norm(g) / np.sqrt(3), 3)
    unit = direction / np.linalg.norm(direction)
    slope = float(gradient(x0) @ unit) * rng.uniform(0.5, 2.0)
    return RefinementRule(start=x0, direction=direction, model_slope=slope, target=target,
                          tolerance=tolerance, max_runs=max_runs)


def calibrate_draws(make_rule, first_seed: int, draws: int) -> tuple[int, list[int]]:
    """(draws calibrated with the true angle within tolerance, runs per draw) of the rule
    make_rule(rng) hands over on draws first_seed, first_seed + 1, ..."""
    hits, runs = 0, []
    for draw in range(draws):
        rng = np.random.default_rng(first_seed + draw)
        rule = make_rule(rng)
        sim = Simulator(rng)
        decision, rounds = run_refinement(rule, sim)
        assert sim.calls == rule.runs_used(rounds) <= rule.max_runs
        true_angle = truth(rule.setting(decision.position))
        hits += decision.action == CALIBRATED and abs(true_angle - TARGET) <= rule.tolerance
        runs.append(sim.calls)
    return hits, runs


def test_reaches_the_target_in_95_percent_of_200_draws_within_budget():
    hits, runs = calibrate_draws(biased_model_rule, 1000, 200)
    assert hits >= 190, f"{hits} of 200 draws calibrated within tolerance"
    assert np.median(runs) <= 100, np.median(runs)


def test_a_calibrated_answer_is_inside_the_tolerance_band():
    rng = np.random.default_rng(7)
    rule, sim = biased_model_rule(rng), Simulator(rng)
    decision, rounds = run_refinement(rule, sim)
    assert decision.action == CALIBRATED
    last = rounds[-1]
    assert abs(last.mean - TARGET) + last.half_width <= rule.tolerance
    assert len(rounds) >= 2 and rounds[0].position == 0.0  # it had to move off the model's optimum
    assert np.all(np.abs(rule.setting(decision.position)) <= 1.0)


def test_target_outside_the_box_is_said_so():
    rng = np.random.default_rng(3)
    rule, sim = biased_model_rule(rng, target=70.0, max_runs=200), Simulator(rng)  # truth tops out near 47
    decision, rounds = run_refinement(rule, sim)
    assert decision.action == NOT_CALIBRATED and decision.reason.startswith(REASON_OUTSIDE), decision
    assert abs(decision.position - rule.s_max) < 1e-9  # it went to the box edge first


def test_noise_too_large_for_the_tolerance_is_said_so():
    rng = np.random.default_rng(5)
    rule = biased_model_rule(rng, tolerance=1.0, max_runs=200)
    decision, _ = run_refinement(rule, Simulator(rng, sd_packing=12.0, sd_run=6.0))
    assert decision.action == NOT_CALIBRATED and decision.reason.startswith(REASON_NOISE), decision


def test_budget_spent_is_said_so():
    rng = np.random.default_rng(11)
    rule = biased_model_rule(rng, max_runs=10)
    sim = Simulator(rng)
    decision, rounds = run_refinement(rule, sim)
    assert decision.action == NOT_CALIBRATED and decision.reason.startswith(REASON_BUDGET), decision
    assert sim.calls <= 10


def test_never_leaves_the_box_and_keeps_a_bracket():
    rng = np.random.default_rng(2)
    rule = biased_model_rule(rng)
    below = Round(0.0, [30.0, 31.0, 29.5, 30.5])
    above = Round(1.0, [45.0, 46.0, 44.5, 45.5])
    dec = rule.decide([below, above])
    assert 0.0 <= dec.position <= 1.0  # between the two measured sides of the target
    far = Round(rule.s_max, [20.0, 21.0, 19.5, 20.5])
    assert rule.s_min - 1e-9 <= rule.decide([far]).position <= rule.s_max + 1e-9


@pytest.mark.parametrize("n_first", [4, 8])
def test_same_rounds_same_decision(n_first):
    rng = np.random.default_rng(9)
    rule = biased_model_rule(rng)
    rule.first_seeds = n_first
    rounds = [Round(0.0, [27.0, 29.0, 28.0, 30.0, 26.5, 28.5, 27.5, 29.5][:n_first])]
    assert rule.decide(rounds) == rule.decide(list(rounds))


def _angles(mean, sd, n, rng):
    """n angles with exactly this mean and sample sd."""
    z = rng.normal(size=n)
    z = (z - z.mean()) / z.std(ddof=1)
    return list(mean + sd * z)


def test_a_close_round_a_few_seeds_short_moves_instead_of_creeping():
    """The default study's rounds 2-5 (2026-12-15): 70 seeds, mean 1.1 deg low, the pooled spread
    asking 2 more seeds per round. Two more seeds cannot bring 1.1 + 1.4 deg inside 2 deg: move."""
    rng = np.random.default_rng(4)
    rule = RefinementRule(start=np.zeros(3), direction=[1.0, 0.0, 0.0], model_slope=10.0, target=TARGET,
                          tolerance=2.0, max_runs=300, max_seeds=250)
    sd = 6.0
    need = rule.seeds_needed(sd)
    last = Round(0.0, _angles(TARGET - 1.1, sd, need - 2, rng))
    dec = rule.decide([last])
    assert dec.position > 0.0 and dec.n_seeds >= need, dec  # moved up, measured with the seeds it needs
    # a close round far short of its seeds still stays and adds them
    early = Round(0.0, _angles(TARGET - 1.1, sd, 8, rng))
    dec = rule.decide([early])
    assert dec.position == 0.0 and dec.n_seeds == need, dec
    # and a round a few seeds short that the 2 seeds can bring inside (0.59 + 1.42 > 2 >= 0.59 + 1.40) stays
    near = Round(0.0, _angles(TARGET - 0.59, sd, need - 2, rng))
    dec = rule.decide([near])
    assert dec.position == 0.0 and dec.n_seeds == need, dec


def test_runs_used_counts_a_setting_by_its_most_seeds_never_less():
    from demcal.calibrate.refine import Round
    rounds = [Round(0.0, [30.0] * 8), Round(0.1, [35.0] * 4), Round(0.0, [30.0] * 4), Round(0.0, [30.0] * 10)]
    # 0.0: 10 seeds (its 4-seed return reuses the first 4 of the 8), 0.1: 4 seeds
    assert RefinementRule.runs_used(rounds) == 14
    assert RefinementRule.runs_used(rounds[:3]) == 12  # the return with fewer seeds costs nothing


def test_a_round_at_the_box_edge_read_back_rounded_is_not_proposed_again():
    """Positions come back from the round files rounded to 6 decimals. A round at the box edge so
    read, still short of the target beyond the edge, must end (target outside) or add seeds, never
    re-propose the same point with the same seeds (the loop seen in YADE on 2026-12-25)."""
    rule = RefinementRule(start=np.array([0.2, -0.1, 0.3]), direction=np.array([0.6, 0.3, 0.74]),
                          model_slope=5.66, target=TARGET, tolerance=5.0, max_runs=50)
    rng = np.random.default_rng(11)
    edge = round(rule.s_max, 6)
    assert edge != rule.s_max  # the case: the file's position is not the exact edge
    # the angle rises towards the edge, as the model says, but not enough
    rounds = [Round(0.0, list(25.0 + rng.normal(0, 5, 6))), Round(edge, list(28.0 + rng.normal(0, 5, 6)))]
    decision = rule.decide(rounds)
    assert not (decision.action == "simulate" and abs(decision.position - edge) <= 1e-6
                and decision.n_seeds <= rounds[-1].n), decision
    # here: at the edge with fewer seeds than the interval needs, so it adds them
    assert decision.reason.startswith("at the box edge"), decision


def _wrong_signed(rng, **kw):
    """The biased hand-over of biased_model_rule with its direction reversed and its slope kept: the
    model says the angle rises along d where it truly falls (the GP's hand-over in YADE on
    2026-12-25: +5.7 deg per unit where the rounds measured -12.9 +- 3.8)."""
    r = biased_model_rule(rng, **kw)
    return RefinementRule(start=r.start, direction=-r.direction, model_slope=r.model_slope, target=r.target,
                          tolerance=r.tolerance, max_runs=r.max_runs)


def test_a_wrong_signed_model_direction_is_overturned_by_the_rounds():
    """Following a wrong-signed slope walks away from the target to the box edge, where the rule said
    'target outside the box' in 100 of 100 draws (3000-3099) before the rounds could overturn it;
    with the contrary measured slope steering, 97 of 100 calibrated within tolerance (median 102 runs)."""
    hits, runs = calibrate_draws(_wrong_signed, 3000, 40)
    assert hits >= 36, f"{hits} of 40 draws calibrated within tolerance"
    assert np.median(runs) <= 130, np.median(runs)


def test_the_contrary_slope_is_the_rounds_line_with_the_seed_as_a_block():
    rule = RefinementRule(start=np.zeros(3), direction=np.array([1.0, 0.0, 0.0]), model_slope=5.0,
                          target=TARGET, tolerance=5.0, max_runs=50)
    packing = np.array([3.0, -2.0, 5.0, -4.0, 1.0, -3.0])  # shared by every setting (common seeds)
    jitter = np.array([0.3, -0.2, 0.1, -0.3, 0.2, -0.1])
    rounds = [Round(s, list(40.0 - 8.0 * s + packing + jitter * (1 + s))) for s in (0.0, -0.4, -0.8)]
    slope = rule.contrary_slope(rounds)
    assert slope is not None and abs(slope + 8.0) < 0.5  # the packing cancels: -8 per unit, measured
    assert RefinementRule(start=np.zeros(3), direction=np.array([1.0, 0.0, 0.0]), model_slope=-5.0,
                          target=TARGET, tolerance=5.0, max_runs=50).contrary_slope(rounds) is None  # agrees
    assert rule.contrary_slope(rounds[:1]) is None  # one setting measures no slope
    flat = [Round(s, list(40.0 + packing + 4.0 * np.random.default_rng(1).normal(size=6))) for s in (0.0, -0.1)]
    assert rule.contrary_slope(flat) is None  # not significant

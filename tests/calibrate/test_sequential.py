"""Sequential calibration on the synthetic truth (tests/calibrate/synthetic.py): it reaches a setting
whose true mean is on target within few runs, is deterministic given its seed, resumes from its
JSON rounds, rejects bad input by name, and hands over to the refine stage's verification."""
from __future__ import annotations

import math

import numpy as np
import pytest

from demcal.calibrate.refine import CALIBRATED, RefinementRule, run_refinement
from demcal.calibrate.sequential import (Round, assess, expected_distance_improvement, fit_emulator, handover,
                                         hit_probability, history_of, propose, run_sequential)
from demcal.errors import UserError
from tests.calibrate.synthetic import BOUNDS, NOISE_SD, TARGET, angle


def simulator(rng):
    return lambda x, seed: float(angle(x)[0] + rng.normal(0.0, NOISE_SD))


def runs_of(rounds):
    return len(history_of(rounds))


@pytest.mark.parametrize("target", [TARGET, 30.0])
def test_reaches_a_truly_on_target_setting_in_a_median_of_at_most_25_runs_at_5_deg(target):
    """Tolerance 5 deg (the tiny CI study's, the one this seed spread allows): over 10 draws the stop
    rule (hit probability >= 0.9) fires in a median of <= 25 runs, and the setting it hands over
    has a true mean within tolerance in at least 8 of 10 (the rule claims 90 %). Target 37.36 puts
    the on-target band through the centre of the box, 30 near its x1 = -1 edge. Measured
    2026-12-16: medians 8 and 14 runs, 10 and 9 of 10 truly on target."""
    runs, on_target = [], 0
    for k in range(10):
        a, rounds = run_sequential(simulator(np.random.default_rng(100 + k)), BOUNDS, target, 5.0,
                                   batch=2, seed=k, max_runs=60)
        assert a["stop"], f"draw {k} spent 60 runs without stopping"
        runs.append(runs_of(rounds))
        on_target += abs(angle(a["best_coded"])[0] - target) <= 5.0
    assert np.median(runs) <= 25, runs
    assert on_target >= 8, on_target


def test_at_2_deg_the_search_reaches_a_truly_on_target_setting_within_25_runs_in_most_draws():
    """Tolerance 2 deg: after at most 24 runs (start + 8 rounds of 2) the emulator's best setting
    has a true mean within 2 deg in at least 7 of 10 draws. The stop rule needs more (the mean
    there must be known to ~1.2 deg at a seed sd of 6: docs/calibration.md gives the numbers)."""
    hits = 0
    for k in range(10):
        a, rounds = run_sequential(simulator(np.random.default_rng(100 + k)), BOUNDS, TARGET, 2.0,
                                   batch=2, seed=k, max_runs=24)
        assert runs_of(rounds) <= 24
        hits += abs(angle(a["best_coded"])[0] - TARGET) <= 2.0
    assert hits >= 7, hits


def test_a_bump_emulator_hands_over_along_the_runs_own_slope():
    """The CI sequential study's start (2026-12-24, tests/workflow/sequential_tiny.yaml on this
    machine: 2 settings x 2 seeds, X9 in [0.4, 0.7], X10 in [0.3, 0.7]) fits X10's length scale at
    its lower bound: the mean is a bump on each setting, its gradient 0 at the hit point, and the
    hand-over used to fail ("flat at the hit point"). It now follows the plane through the emulator's
    means at the settings: the direction from the low setting to the high one, the secant slope."""
    bounds = [[0.4, 0.7], [0.3, 0.7]]
    lo, hi = [0.53546948665753, 0.366774782538414], [0.6551756401546299, 0.6725464019924402]
    history = [{"setting": hi, "seed": 7001, "value": 57.96866678515878},
               {"setting": hi, "seed": 7002, "value": 61.64321966762673},
               {"setting": lo, "seed": 7003, "value": 36.342546866575724},
               {"setting": lo, "seed": 7004, "value": 33.94518550810039}]
    em = fit_emulator(history, bounds, seed=0)
    start = em.replicates.settings[1]
    assert np.linalg.norm(em.gradient(start)) < 1e-6  # the case: a flat mean at the hit point
    line = handover(em, start)
    dx = em.replicates.settings[0] - em.replicates.settings[1]
    assert np.allclose(line["direction"], dx / np.linalg.norm(dx))
    means = em.predict(em.replicates.settings)[0]  # the emulator's means there (near the runs': sd 1.5)
    assert math.isclose(line["model_slope"], (means[0] - means[1]) / np.linalg.norm(dx))
    assert abs(means[0] - np.mean([57.96866678515878, 61.64321966762673])) < 1.0


def test_runs_with_one_mean_give_no_hand_over_line():
    history = [{"setting": s, "seed": k, "value": v} for k, (s, v) in
               enumerate([([0.5, 0.5], 40.0), ([0.5, 0.5], 42.0), ([0.6, 0.4], 41.0), ([0.6, 0.4], 41.0)])]
    em = fit_emulator(history, [[0.4, 0.7], [0.3, 0.7]], seed=0)
    with pytest.raises(UserError, match="flat"):
        handover(em, em.replicates.settings[0])


def test_the_hand_over_point_verifies_in_the_refine_stage():
    """The stop rule's point and the emulator's gradient there start the existing RefinementRule,
    whose criterion (the 95 % interval of its own mean inside target +- tolerance) says calibrated."""
    rng = np.random.default_rng(42)
    a, rounds = run_sequential(simulator(rng), BOUNDS, TARGET, 5.0, batch=2, seed=3, max_runs=60)
    em = fit_emulator(history_of(rounds), BOUNDS, seed=3 + len(rounds))
    line = handover(em, a["best_coded"])
    assert math.isclose(np.linalg.norm(line["direction"]), 1.0)
    rule = RefinementRule(start=np.array(line["start"]), direction=np.array(line["direction"]),
                          model_slope=line["model_slope"], target=TARGET, tolerance=5.0, max_runs=100)
    done: dict[tuple, list[float]] = {}

    def simulate(x, n, first=0):
        have = done.setdefault(tuple(np.round(x, 12)), [])
        while len(have) < n:
            have.append(float(angle(x)[0] + rng.normal(0.0, NOISE_SD)))
        return have[:n]

    decision, _ = run_refinement(rule, simulate)
    assert decision.action == CALIBRATED, decision.reason


def test_same_seed_same_proposals_and_another_seed_other_ones():
    first = propose([], BOUNDS, TARGET, 2.0, batch=2, seed=7)
    assert first == propose([], BOUNDS, TARGET, 2.0, batch=2, seed=7)
    assert first != propose([], BOUNDS, TARGET, 2.0, batch=2, seed=8)
    rng = np.random.default_rng(0)
    history = [{"setting": s, "value": float(angle(s)[0] + rng.normal(0, NOISE_SD))} for s in first]
    nxt = propose(history, BOUNDS, TARGET, 2.0, batch=3, seed=7)
    assert len(nxt) == 3
    assert nxt == propose(history, BOUNDS, TARGET, 2.0, batch=3, seed=7)


def test_min_spacing_keeps_the_picks_of_one_batch_apart():
    rng = np.random.default_rng(3)
    start = propose([], BOUNDS, TARGET, 2.0, batch=2, seed=3)
    history = [{"setting": s, "value": float(angle(s)[0] + rng.normal(0, NOISE_SD))} for s in start]
    picks = np.array(propose(history, BOUNDS, TARGET, 2.0, batch=4, seed=3, min_spacing=0.3))
    gaps = [np.linalg.norm(a - b) for i, a in enumerate(picks) for b in picks[i + 1:]]
    assert min(gaps) >= 0.3


def test_start_design_replicates_every_setting_and_stays_in_the_box():
    bounds = [[0.3, 0.7], [0.01, 0.05], [100.0, 300.0]]
    start = propose([], bounds, 37.0, 2.0, batch=2, seed=1)
    settings = {tuple(s) for s in start}
    assert len(start) == 2 * len(settings) == 16       # 8 Sobol settings (3 factors), 2 seeds each
    arr = np.array(start)
    assert np.all(arr >= np.array(bounds)[:, 0]) and np.all(arr <= np.array(bounds)[:, 1])


def test_rounds_round_trip_through_json_and_resume_with_the_same_proposal(tmp_path):
    """A killed loop resumes from its finished rounds' JSON files: the next proposal is the one the
    uninterrupted loop made (the statistics side of the checkpoint-per-round issue; no Snakemake)."""
    rng = np.random.default_rng(9)
    _, rounds = run_sequential(simulator(rng), BOUNDS, TARGET, 2.0, batch=2, seed=5, max_runs=14)
    for r in rounds:
        r.to_json(tmp_path / f"{r.index}.json")
    back = [Round.from_json(tmp_path / f"{i}.json") for i in range(len(rounds))]
    assert [asdict_ish(r) for r in back] == [asdict_ish(r) for r in rounds]
    live = propose(history_of(rounds), BOUNDS, TARGET, 2.0, 2, 5 + len(rounds))
    resumed = propose(history_of(back), back[-1].bounds, back[-1].target, back[-1].tolerance, 2, 5 + len(back))
    assert resumed == live


def asdict_ish(r: Round) -> tuple:
    return (r.index, r.proposed, r.seeds, r.runs, r.assessment)


def test_acquisitions_in_closed_form_agree_with_monte_carlo():
    rng = np.random.default_rng(0)
    mean, sd, target, tol, best = 36.0, 2.5, 37.36, 2.0, 1.5
    f = rng.normal(mean, sd, 400_000)
    assert hit_probability(np.array([mean]), np.array([sd]), target, tol)[0] == pytest.approx(
        np.mean(np.abs(f - target) <= tol), abs=3e-3)
    assert expected_distance_improvement(np.array([mean]), np.array([sd]), target, best)[0] == pytest.approx(
        np.mean(np.maximum(0.0, best - np.abs(f - target))), abs=3e-3)


def test_stop_rule_reports_a_point_inside_the_bounds_with_its_probability():
    rng = np.random.default_rng(2)
    start = propose([], [[0.3, 0.7], [0.3, 0.7]], TARGET, 5.0, batch=2, seed=2)
    to_coded = lambda s: (np.asarray(s) - 0.5) / 0.2
    history = [{"setting": s, "value": float(angle(to_coded(s))[0] + rng.normal(0, NOISE_SD))} for s in start]
    a = assess(history, [[0.3, 0.7], [0.3, 0.7]], TARGET, 5.0, threshold=0.9, seed=2)
    assert 0.3 <= min(a.best_setting) and max(a.best_setting) <= 0.7
    assert 0 <= a.hit_probability <= 1 and a.stop == (a.hit_probability >= 0.9)
    assert a.noise_df == len(start) // 2


@pytest.mark.parametrize("kwargs, field", [
    ({"bounds": [[1.0, -1.0], [-1.0, 1.0]]}, "bounds"),
    ({"bounds": [[0.0, 0.0], [-1.0, 1.0]]}, "bounds"),
    ({"tolerance": 0.0}, "tolerance"),
    ({"tolerance": -2.0}, "tolerance"),
    ({"batch": 0}, "batch"),
    ({"target": math.nan}, "target"),
])
def test_bad_input_is_a_user_error_naming_the_field(kwargs, field):
    args = {"history": [], "bounds": BOUNDS, "target": TARGET, "tolerance": 2.0, "batch": 2, "seed": 0} | kwargs
    with pytest.raises(UserError, match=field):
        propose(**args)


def test_a_nan_response_in_the_history_is_a_user_error_naming_the_run():
    history = [{"setting": [0.0, 0.0], "value": 30.0}, {"setting": [0.0, 0.0], "value": math.nan}]
    with pytest.raises(UserError, match=r"history\[1\]\.value"):
        propose(history, BOUNDS, TARGET, 2.0, batch=1, seed=0)
    with pytest.raises(UserError, match=r"history\[1\]\.value"):
        propose([history[0], {"setting": [0.0, 0.0], "value": None}], BOUNDS, TARGET, 2.0, batch=1, seed=0)
    with pytest.raises(UserError, match=r"history\[0\]\.setting"):
        propose([{"setting": [3.0, 0.0], "value": 30.0}], BOUNDS, TARGET, 2.0, batch=1, seed=0)


def test_decide_takes_the_decisions_run_sequential_takes():
    """The workflow's checkpoint (one `decide` per round, on the runs before it) and the in-process
    loop take the same decisions: same settings, same seeds, same hand-over."""
    from demcal.calibrate.sequential import Settings, decide
    sim = simulator(np.random.default_rng(21))
    a, rounds = run_sequential(sim, BOUNDS, TARGET, 5.0, batch=2, seed=4, max_runs=30, seed_base=700)
    s = Settings(batch=2, seed=4, max_runs=30, seed_base=700)
    for k, r in enumerate(rounds):
        d = decide(history_of(rounds[:k]), k, BOUNDS, TARGET, 5.0, s)
        assert d["action"] == "simulate" and d["settings"] == r.proposed and d["seeds"] == r.seeds
    last = decide(history_of(rounds), len(rounds), BOUNDS, TARGET, 5.0, s)
    assert last["action"] == "handover" and last["assessment"] == a
    assert last["reason"] == ("threshold" if a["stop"] else "max_runs")
    assert last["best_setting"] == a["best_setting"] and len(last["line"]["direction"]) == 2


def test_decide_refuses_a_budget_below_its_start_design():
    from demcal.calibrate.sequential import Settings, decide
    with pytest.raises(UserError, match="max_runs"):
        decide([], 0, BOUNDS, TARGET, 5.0, Settings(max_runs=3))


def test_history_from_run_files_names_a_run_that_lacks_the_searched_factors(tmp_path):
    from demcal.calibrate.sequential_files import history_of as files_history
    d = {"round": 0, "action": "simulate", "seeds": [7001], "settings": [[0.5, 0.4]]}
    good = {"factor_levels": {"X9": 0.5, "X10": 0.4}, "angle_deg": 36.0, "seed": 7001}
    h = files_history([d], ["X9", "X10"], "angle_deg", read=lambda p: good)
    assert h == [{"setting": [0.5, 0.4], "seed": 7001, "value": 36.0, "round": 0}]
    with pytest.raises(UserError, match=r"results/sequential/runs/0/7001/result.json.*X10"):
        files_history([d], ["X9", "X10"], "angle_deg", read=lambda p: {"factor_levels": {"X9": 0.5}, "angle_deg": 3})
    with pytest.raises(UserError, match="angle_deg is None"):
        files_history([d], ["X9", "X10"], "angle_deg", read=lambda p: {**good, "angle_deg": None})

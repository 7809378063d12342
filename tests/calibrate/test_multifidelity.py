"""Two-level co-kriging on a synthetic pair of fidelities: the expensive response is a scaled,
shifted cheap one plus a small trend (y_hi = 1.25 y_lo - 5 + x2), the cheap one has structure a
few expensive runs cannot resolve on their own."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import qmc

from demcal.calibrate.emulator import Emulator
from demcal.calibrate.multifidelity import CoKriging
from demcal.errors import UserError

GRID = 2.0 * qmc.Sobol(2, scramble=True, seed=999).random(512) - 1.0


def cheap(X):
    X = np.atleast_2d(X)
    return 30.0 + 5.0 * X[:, 0] - 3.0 * X[:, 1] + 4.0 * np.sin(3.0 * X[:, 0]) * np.cos(2.0 * X[:, 1])


def expensive(X):
    X = np.atleast_2d(X)
    return 1.25 * cheap(X) - 5.0 + 1.0 * X[:, 1]


def rmse(model):
    return float(np.sqrt(np.mean((model.predict(GRID)[0] - expensive(GRID)) ** 2)))


def nested_runs(draw, n_cheap, n_expensive, sd, rng):
    """The expensive settings are the first of the cheap design's Sobol points (a nested design)."""
    S = 2.0 * qmc.Sobol(2, scramble=True, seed=draw).random(128) - 1.0
    X_lo, X_hi = np.repeat(S[:n_cheap], 2, axis=0), np.repeat(S[:n_expensive], 2, axis=0)
    return (X_lo, cheap(X_lo) + rng.normal(0.0, sd, len(X_lo)),
            X_hi, expensive(X_hi) + rng.normal(0.0, sd, len(X_hi)))


def test_half_the_expensive_runs_for_the_same_accuracy_at_a_low_seed_noise():
    """Seed sd 2 on both levels (a less noisy, nearer-converged profile: an assumption, not a
    measurement). Over 10 draws, co-kriging on 96 cheap settings x 2 seeds + 8 expensive settings x 2
    predicts the expensive mean at least as well (median RMSE over the box) as a single-fidelity GP
    on 16 expensive settings x 2: half the expensive runs. Measured 2026-12-16: 1.24 vs 1.39 deg
    (co-kriging better in 6 of the 10 draws)."""
    cok, single = [], []
    for draw in range(10):
        rng = np.random.default_rng(900 + draw)
        X_lo, y_lo, X_hi, y_hi = nested_runs(draw, 96, 8, 2.0, rng)
        cok.append(rmse(CoKriging(seed=draw, n_restarts=1).fit(X_lo, y_lo, X_hi, y_hi)))
        S = 2.0 * qmc.Sobol(2, scramble=True, seed=draw).random(16) - 1.0
        X = np.repeat(S, 2, axis=0)
        single.append(rmse(Emulator(n_restarts=1, seed=draw).fit(X, expensive(X) + rng.normal(0.0, 2.0, len(X)))))
    assert np.median(cok) <= np.median(single), (np.median(cok), np.median(single))


def test_rho_and_the_offset_are_recovered_when_the_runs_are_nearly_exact():
    rng = np.random.default_rng(1)
    X_lo, y_lo, X_hi, y_hi = nested_runs(0, 64, 16, 0.2, rng)
    ck = CoKriging(seed=0).fit(X_lo, y_lo, X_hi, y_hi)
    assert ck.rho == pytest.approx(1.25, abs=0.1)
    assert rmse(ck) < 0.5
    m, s, s_run = ck.predict(GRID[:5])
    assert np.all(s_run > s) and np.all(s > 0)


def test_mismatched_factors_are_a_user_error():
    rng = np.random.default_rng(2)
    X_lo, y_lo, X_hi, y_hi = nested_runs(0, 16, 4, 1.0, rng)
    with pytest.raises(UserError, match="expensive runs"):
        CoKriging().fit(X_lo, y_lo, np.hstack([X_hi, X_hi[:, :1]]), y_hi)


def _two_level_search(draw, target=40.0, tolerance=3.0, sd=2.0, max_runs=40):
    """decide() with a cheap fidelity, driven in process as the workflow's checkpoints drive it."""
    from demcal.calibrate.sequential import Fidelities, Settings, decide
    rng = np.random.default_rng(500 + draw)
    bounds = [[-1.0, 1.0], [-1.0, 1.0]]
    s, f = Settings(batch=2, seed=draw, max_runs=max_runs, seed_base=100), Fidelities(cheap_settings=16)
    hi, lo, decisions = [], [], []
    for k in range(60):
        d = decide(hi, k, bounds, target, tolerance, s, cheap_history=lo, fidelities=f)
        decisions.append(d)
        if d["action"] != "simulate":
            return d, decisions, hi, lo
        for x, fid, seed in zip(d["settings"], d["fidelity"], d["seeds"]):
            model = expensive if fid == "expensive" else cheap
            (hi if fid == "expensive" else lo).append(
                {"setting": x, "seed": seed, "value": float(model(np.array(x))[0] + rng.normal(0.0, sd))})
    raise AssertionError("no hand-over in 60 rounds")


def test_two_level_search_starts_nested_then_runs_the_expensive_fidelity_only():
    final, decisions, hi, lo = _two_level_search(0)
    d0 = decisions[0]
    n_hi = d0["fidelity"].count("expensive")
    assert n_hi == 8 and d0["fidelity"].count("cheap") == 32  # 4 settings x 2 seeds; 16 x 2
    first_cheap = [x for x, f in zip(d0["settings"], d0["fidelity"]) if f == "cheap"][::2][:4]
    assert first_cheap == d0["settings"][:n_hi:2]  # the expensive start is the cheap start's first points
    seeds = [sd for d in decisions[:-1] for sd in d["seeds"]]
    assert len(seeds) == len(set(seeds)) == len(hi) + len(lo)  # one fresh seed per run, both levels
    assert all(set(d["fidelity"]) == {"expensive"} for d in decisions[1:-1])
    assert len(lo) == 32 and len(hi) <= 40
    assert final["action"] == "handover" and len(final["line"]["direction"]) == 2
    again, *_ = _two_level_search(0)
    assert again == final  # deterministic given the seeds


def test_two_level_search_hands_over_truly_on_target_settings():
    """Over 6 draws (seed sd 2, +-3 deg), the hand-over point's true expensive mean lies within the
    tolerance in at least 5 (the stop rule claims 90 %)."""
    ok = 0
    for draw in range(6):
        final, *_ = _two_level_search(draw)
        ok += abs(expensive(np.array(final["best_setting"]))[0] - 40.0) <= 3.0
    assert ok >= 5, ok

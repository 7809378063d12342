"""The workflow's second response (calibration.posterior.bending), in pure Python on the synthetic
truth: where its runs go (spread over the angle's posterior), their seeds, and that the strength's
GP from those few runs narrows the posterior across the angle's ridge while the intervals still hold
the true setting."""
from __future__ import annotations

import numpy as np
import pytest

from demcal.calibrate.emulator import Emulator
from demcal.calibrate.posterior import Response, narrowing, sample_posterior
from demcal.calibrate.posterior_inputs import bending_response, bending_seeds, spread_settings
from demcal.errors import UserError
from tests.calibrate.synthetic import BENDING_NOISE_SD, NOISE_SD, angle, bending
from tests.calibrate.test_posterior import ANGLE_MEASURED_SD, BENDING_MEASURED_SD, BOX, FACTORS, design_runs


def test_spread_settings_are_distinct_spread_and_repeatable():
    rng = np.random.default_rng(0)
    ridge = np.c_[np.linspace(-1, 1, 400), 0.3 * np.linspace(-1, 1, 400)] + rng.normal(0, 0.02, (400, 2))
    pts = spread_settings(ridge, 5)
    assert len(np.unique(pts.round(9), axis=0)) == 5
    assert np.array_equal(pts, spread_settings(ridge, 5))
    # maximin reaches both ends of the ridge, not 5 points near its middle
    assert pts[:, 0].min() < -0.9 and pts[:, 0].max() > 0.9
    with pytest.raises(UserError, match="calibration.posterior.bending.settings"):
        spread_settings(np.zeros((50, 2)), 3)


def test_bending_seeds_are_one_fresh_seed_per_run():
    seeds = bending_seeds({"seed_base": 9500, "seeds": 2}, 3)
    assert seeds == [[9501, 9502], [9503, 9504], [9505, 9506]]


def narrowed(draw):
    """One draw: the angle's emulator from 16 settings x 2 seeds, the second response from 6
    settings x 2 seeds spread over the angle's posterior; (smallest width ratio, truth inside?)."""
    rng = np.random.default_rng(draw)
    x_true = np.array([0.3, -0.2])
    X = design_runs(draw, rng, n_settings=16, seeds=2)
    em = Emulator(n_restarts=1, seed=draw).fit(X, angle(X) + rng.normal(0.0, NOISE_SD, len(X)))
    angle_r = Response("angle", em, float(angle(x_true[None])[0]), ANGLE_MEASURED_SD)
    alone = sample_posterior([angle_r], FACTORS, BOX, seed=draw)
    pts = np.repeat(spread_settings(alone.sample, 6), 2, axis=0)
    y = bending(pts) + rng.normal(0.0, BENDING_NOISE_SD, len(pts))
    bend = bending_response(pts, y, np.array(BOX), float(bending(x_true[None])[0]), BENDING_MEASURED_SD, seed=draw)
    joint = sample_posterior([angle_r, bend], FACTORS, BOX, seed=draw)
    ci = joint.intervals(0.90)
    return min(v["ratio"] for v in narrowing(alone, joint).values()), bool(np.all((ci[:, 0] <= x_true) & (x_true <= ci[:, 1])))


def test_strength_runs_on_the_angle_posterior_narrow_it_and_keep_the_truth():
    # at the tiny profile's noise (6 deg, 5 kPa a run) 12 mats narrow the posterior by ~5-50 %
    # depending on the draw (measured 2026-12-21: smallest width ratio 0.52-0.92 over these 6 draws, mean 0.76)
    ratios, inside = zip(*(narrowed(d) for d in range(6)))
    assert np.mean(ratios) < 0.85, ratios
    assert all(r <= 1.05 for r in ratios), ratios  # never wider than the angle alone (beyond sampling noise)
    assert sum(inside) >= 5, inside

"""The posterior of the settings given a measured target, on the synthetic truth: coverage of its
nominal 90 % intervals over 100 draws of a true setting (simulation-based calibration), the ridge
along which the angle stays on target, a second response narrowing it, and the files."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.stats import qmc

from demcal.calibrate.emulator import Emulator
from demcal.calibrate.posterior import (Response, narrowing, sample_posterior, weighted_quantiles,
                                        write_posterior)
from demcal.errors import UserError
from tests.calibrate.synthetic import BENDING_NOISE_SD, NOISE_SD, angle, bending

ANGLE_MEASURED_SD = 1.5      # deg: a lab mean of a few repeats (an assumption of this test)
BENDING_MEASURED_SD = 2.0    # kPa
FACTORS, BOX = ["x1", "x2"], [[-1.0, 1.0], [-1.0, 1.0]]


def design_runs(draw, rng, n_settings=16, seeds=2, d=2):
    S = 2.0 * qmc.Sobol(d, scramble=True, seed=draw).random(n_settings) - 1.0
    return np.repeat(S, seeds, axis=0)


class WithoutEmulatorSd(Response):
    """The likelihood with the emulator's own uncertainty left out: the control that shows the
    coverage check can fail."""

    def log_likelihood(self, X):
        mean, _, _ = self.emulator.predict(X)
        return -0.5 * (self.measured - mean) ** 2 / self.measured_sd ** 2


def coverage(n_draws=100, two_responses=False, response_class=Response):
    """Simulation-based calibration: a true setting x* from the prior, the measured value(s) from
    the truth at x* plus the measurement's noise, emulators fitted to fresh noisy runs (16 settings
    x 2 seeds); count how often each factor's 90 % interval, and the interval along the posterior's
    best-identified direction, contain x*."""
    per_factor, along = np.zeros(2), 0
    for draw in range(n_draws):
        rng = np.random.default_rng(7000 + draw)
        x_true = rng.uniform(-1.0, 1.0, 2)
        X = design_runs(draw, rng)
        em = Emulator(n_restarts=1, seed=draw).fit(X, angle(X) + rng.normal(0.0, NOISE_SD, len(X)))
        responses = [response_class("angle", em, float(angle(x_true)[0] + rng.normal(0.0, ANGLE_MEASURED_SD)),
                                    ANGLE_MEASURED_SD)]
        if two_responses:
            em_b = Emulator(n_restarts=1, seed=draw).fit(X, bending(X) + rng.normal(0.0, BENDING_NOISE_SD, len(X)))
            responses.append(response_class("bending", em_b,
                                            float(bending(x_true)[0] + rng.normal(0.0, BENDING_MEASURED_SD)),
                                            BENDING_MEASURED_SD))
        post = sample_posterior(responses, FACTORS, BOX, n_points=1 << 13, seed=draw, resample=10, min_ess=10)
        ci = post.intervals(0.90)
        per_factor += (ci[:, 0] <= x_true) & (x_true <= ci[:, 1])
        v = np.array(post.directions()[-1]["vector_coded"])
        lo, hi = weighted_quantiles(post.points @ v, post.weights, [0.05, 0.95])
        along += lo <= x_true @ v <= hi
    return per_factor, along


def test_nominal_90_percent_intervals_cover_the_truth_in_at_least_85_of_100_draws():
    """Measured 2026-12-16: x1 91, x2 89 of 100, 90 across the ridge."""
    per_factor, along = coverage()
    assert np.all(per_factor >= 85), per_factor
    assert along >= 85, along          # the across-ridge direction: the one the angle identifies


def test_the_coverage_check_fails_when_the_emulator_sd_is_left_out():
    """Control: the same draws with a likelihood that trusts the emulator's mean as exact. Measured
    2026-12-16: 79 and 82 of 100 per factor, 77 across the ridge."""
    per_factor, along = coverage(response_class=WithoutEmulatorSd)
    assert min(per_factor.min(), along) < 85, (per_factor, along)


def test_with_the_bending_strength_too_the_intervals_still_cover():
    """Measured 2026-12-16: x1 92, x2 92 of 100, 88 along the best-identified direction."""
    per_factor, along = coverage(two_responses=True)
    assert np.all(per_factor >= 85), per_factor
    assert along >= 85, along


def fitted(draw=0, d=2, response=angle, noise=NOISE_SD):
    """A well-fed emulator (32 settings x 4 seeds) for the tests of the posterior's mechanics: with
    the coverage tests' 32 runs its own sd (2-3 deg) blurs every direction toward the box."""
    rng = np.random.default_rng(draw)
    X = design_runs(draw, rng, n_settings=32, seeds=4, d=d)
    y = response(X[:, :2]) + rng.normal(0.0, noise, len(X))
    return Emulator(seed=draw).fit(X, y)


def test_the_widest_direction_is_the_ridge_along_which_the_angle_stays_on_target():
    post = sample_posterior([Response("angle", fitted(), 37.36, ANGLE_MEASURED_SD)], FACTORS, BOX, seed=1)
    widest, narrowest = post.directions()
    # the truth's gradient at the centre is (6, -4): the on-target contour runs along (4, 6)
    ridge = np.array([4.0, 6.0]) / math.hypot(4.0, 6.0)
    assert abs(np.dot(widest["vector_coded"], ridge)) > 0.9
    assert widest["sd_over_prior"] > 2 * narrowest["sd_over_prior"]


def test_an_inert_factor_keeps_its_prior_width_and_is_reported_unidentified():
    em = fitted(d=3)
    post = sample_posterior([Response("angle", em, 37.36, ANGLE_MEASURED_SD)], ["x1", "x2", "x3"],
                            [[-1, 1]] * 3, seed=2)
    ci = post.intervals()
    assert ci[2, 1] - ci[2, 0] > 1.6          # a uniform's 90 % interval is 1.8 wide
    widest = post.directions()[0]
    assert not widest["identified"]


def test_a_second_response_narrows_the_intervals():
    em_a, em_b = fitted(3), fitted(3, response=bending, noise=BENDING_NOISE_SD)
    x_true = np.array([0.3, -0.2])
    a = Response("angle", em_a, float(angle(x_true)[0]), ANGLE_MEASURED_SD)
    b = Response("bending", em_b, float(bending(x_true)[0]), BENDING_MEASURED_SD, unit="kPa")
    alone = sample_posterior([a], FACTORS, BOX, seed=3)
    joint = sample_posterior([a, b], FACTORS, BOX, seed=3)
    ratios = [v["ratio"] for v in narrowing(alone, joint).values()]
    assert max(ratios) < 0.8, ratios


def test_the_seed_noise_of_a_mean_of_few_runs_widens_the_posterior():
    em = fitted(4)
    mean_response = sample_posterior([Response("angle", em, 37.36, ANGLE_MEASURED_SD)], FACTORS, BOX, seed=4)
    one_run = sample_posterior([Response("angle", em, 37.36, ANGLE_MEASURED_SD, runs=1)], FACTORS, BOX, seed=4)
    assert one_run.directions()[-1]["sd_coded"] > 1.3 * mean_response.directions()[-1]["sd_coded"]


def test_posterior_files(tmp_path):
    post = sample_posterior([Response("angle", fitted(5), 37.36, ANGLE_MEASURED_SD)], ["X9", "X10"],
                            [[0.4, 0.7], [0.3, 0.7]], seed=5, resample=500)
    write_posterior(post, tmp_path, extra={"target_deg": 37.36})
    lines = (tmp_path / "posterior.csv").read_text().splitlines()
    assert lines[0] == "X9,X10" and len(lines) == 501
    values = np.loadtxt(tmp_path / "posterior.csv", delimiter=",", skiprows=1)
    assert values[:, 0].min() >= 0.4 and values[:, 0].max() <= 0.7
    summary = json.loads((tmp_path / "posterior.json").read_text())
    lo, hi = summary["factors"]["X9"]["interval"]
    assert 0.4 <= lo < hi <= 0.7
    assert summary["target_deg"] == 37.36 and summary["effective_sample_size"] > 200
    assert (tmp_path / "posterior.png").stat().st_size > 10_000


def test_bad_posterior_input_is_a_user_error():
    em = fitted(6)
    with pytest.raises(UserError, match="measured_sd"):
        Response("angle", em, 37.0, -1.0)
    with pytest.raises(UserError, match="measured"):
        Response("angle", em, math.nan, 1.0)
    with pytest.raises(UserError, match="bounds"):
        sample_posterior([Response("angle", em, 37.0, 1.0)], FACTORS, [[1, -1], [-1, 1]])
    with pytest.raises(UserError, match="number of factors"):
        sample_posterior([Response("angle", em, 37.0, 1.0)], ["x1", "x2", "x3"], [[-1, 1]] * 3)
    with pytest.raises(UserError, match="effective sample size"):
        # a target far outside what the box reaches, measured to 0.01 deg: a handful of points carry it
        sample_posterior([Response("angle", em, 60.0, 0.01)], FACTORS, BOX, n_points=1024)

"""The GP emulator: seed noise from replicates, predictive sds, and the coverage of its 90 % interval
of the mean response at held-out settings (synthetic truth, tests/calibrate/synthetic.py)."""
from __future__ import annotations

import math
import numpy as np
import pytest
from scipy.stats import qmc

from demcal.calibrate.emulator import Emulator, group_replicates
from demcal.errors import UserError
from tests.calibrate.synthetic import NOISE_SD, angle


def replicated_design(n_settings, seeds, rng, seed=0):
    S = 2.0 * qmc.Sobol(2, scramble=True, seed=seed).random(n_settings) - 1.0
    X = np.repeat(S, seeds, axis=0)
    return X, angle(X) + rng.normal(0.0, NOISE_SD, len(X))


def test_noise_from_replicates_is_within_a_factor_1_5_of_the_truth():
    """12 settings x 4 seeds (36 df) over 100 draws: the pooled within-setting sd is within a factor
    1.5 of the true 6 deg every time and unbiased as a variance, while the spread of all runs, which
    mixes in the factor effects, overstates it by ~50 %."""
    ratios, variances, naive = [], [], []
    for draw in range(100):
        rng = np.random.default_rng(300 + draw)
        X, y = replicated_design(16, 4, rng, seed=draw)
        X, y = X[:48], y[:48]
        em = Emulator(n_restarts=0, seed=draw).fit(X, y)
        assert em.replicates.noise_df == 36
        ratios.append(em.noise_sd / NOISE_SD)
        variances.append(em.noise_variance)
        naive.append(np.var(y, ddof=1))
    ratios = np.array(ratios)
    assert np.all((ratios > 1 / 1.5) & (ratios < 1.5)), (ratios.min(), ratios.max())
    # mean of 100 variance estimates: sd 36 sqrt(2/36) / 10 = 0.85 deg^2; 8 % is ~3.4 of them
    assert abs(np.mean(variances) / NOISE_SD ** 2 - 1) < 0.08, np.mean(variances)
    # the spread of all runs is the noise plus the factors' effects (variance 17.8 deg^2 over the box)
    assert np.mean(naive) > 1.3 * NOISE_SD ** 2


def test_group_replicates_pools_within_setting_variance_only():
    X = [[0, 0], [0, 0], [0, 0], [1, 1], [1, 1], [0.5, -1]]
    y = [10.0, 12.0, 14.0, 100.0, 104.0, 50.0]
    rep = group_replicates(X, y)
    assert rep.counts.tolist() == [3, 2, 1]
    assert rep.means.tolist() == [12.0, 102.0, 50.0]
    assert rep.noise_df == 3
    assert rep.noise_variance == pytest.approx((4 + 0 + 4 + 4 + 4) / 3)


def test_one_run_sd_adds_the_seed_noise_to_the_mean_sd():
    rng = np.random.default_rng(1)
    X, y = replicated_design(8, 2, rng)
    em = Emulator(seed=1).fit(X, y)
    mean, sd_mean, sd_run = em.predict([[0.1, -0.3], [0.9, 0.9]])
    assert np.allclose(sd_run ** 2, sd_mean ** 2 + em.noise_variance)
    assert np.all(sd_mean > 0)


def test_no_replicates_is_a_user_error_unless_a_noise_is_given():
    X = [[0, 0], [1, 1], [-1, 0.5]]
    with pytest.raises(UserError, match="replicates"):
        Emulator().fit(X, [30.0, 40.0, 35.0])
    em = Emulator(noise_variance=36.0).fit(X, [30.0, 40.0, 35.0])
    assert em.noise_variance == 36.0


def test_nan_response_is_a_user_error():
    with pytest.raises(UserError, match="response of run 1"):
        Emulator().fit([[0, 0], [0, 0]], [30.0, math.nan])


def test_90_percent_interval_of_the_mean_at_held_out_settings_is_at_most_slightly_overconfident():
    """100 draws, each a fresh emulator on 16 settings x 2 seeds, 5 held-out settings per draw: the
    interval mean +- 1.645 sd_mean contains the true mean in >= 80 % of the 500. Measured
    2026-12-16: 85.4 % of these 500 (83.8 % of 2,000 over 400 draws): the plug-in hyperparameters and a noise estimate on
    16 df make the emulator's own interval a little narrow. The issue's 85 % criterion is the
    posterior's (test_posterior.py), which carries the measured value's noise as well."""
    covered = []
    for draw in range(100):
        rng = np.random.default_rng(500 + draw)
        X, y = replicated_design(16, 2, rng, seed=draw)
        em = Emulator(n_restarts=1, seed=draw).fit(X, y)
        x_new = rng.uniform(-1, 1, (5, 2))
        m, s, _ = em.predict(x_new)
        covered.extend(np.abs(m - angle(x_new)) <= 1.645 * s)
    assert np.mean(covered) >= 0.80, np.mean(covered)

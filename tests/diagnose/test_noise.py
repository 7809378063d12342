"""The standardised residual against scipy's Welch test, and its seed-only form."""
import numpy as np
import pytest
from scipy import stats

from demcal.diagnose.noise import standardised_residual


def test_welch_matches_scipy():
    rng = np.random.default_rng(0)
    sim, rec = rng.normal(0, 1, 5), rng.normal(0.5, 2, 3)
    res = standardised_residual(sim, rec)
    ref = stats.ttest_ind(rec, sim, equal_var=False)
    assert res.statistic == pytest.approx(ref.statistic) and res.p_value == pytest.approx(ref.pvalue)
    assert "Welch" in res.noise


def test_one_replicate_is_a_prediction_interval_on_the_seeds():
    sim = np.array([1.0, 2.0, 3.0, 4.0])
    res = standardised_residual(sim, [6.0])
    se = sim.std(ddof=1) * np.sqrt(1 / 4 + 1)
    assert res.statistic == pytest.approx((6.0 - 2.5) / se) and res.df == 3
    assert res.noise.startswith("seed noise only")
    mean_of_5 = standardised_residual(sim, [6.0], rec_n=5)
    assert mean_of_5.se == pytest.approx(sim.std(ddof=1) * np.sqrt(1 / 4 + 1 / 5))


def test_zero_scatter():
    assert standardised_residual([1.0, 1.0], [1.0]).p_value == 1.0
    assert standardised_residual([1.0, 1.0], [2.0]).p_value == 0.0


def test_resolution_floor_on_identical_quantised_replicates():
    # every replicate on the same sample of its grid: no spread, yet each side's mean is only known
    # to within its sampling step q (variance q^2/12, shared by the replicates: not divided by them)
    q_sim, q_rec = 2.0e-5, 1.0e-5
    res = standardised_residual([4e-5] * 3, [6e-5] * 3, sim_step=q_sim, rec_step=q_rec)
    assert res.se == pytest.approx(np.sqrt(q_sim**2 / 12 + q_rec**2 / 12))
    assert np.isfinite(res.statistic) and "floored" in res.noise
    # a spread larger than the rounding is used as it is (no floor)
    rng = np.random.default_rng(1)
    sim, rec = rng.normal(0, 1, 5), rng.normal(0.5, 2, 3)
    assert standardised_residual(sim, rec, sim_step=1e-3, rec_step=1e-3).se == pytest.approx(standardised_residual(sim, rec).se)


def test_resolution_floor_with_one_recorded_value():
    res = standardised_residual([1.0, 1.0, 1.0], [1.5], sim_step=0.3, rec_step=0.6)
    assert res.se == pytest.approx(np.sqrt(0.3**2 / 12 + 0.6**2 / 12)) and res.df == 2

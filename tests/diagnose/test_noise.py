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


def test_resolution_floor_is_a_floor_not_an_addition():
    sim, rec = np.array([1.0, 1.1, 1.0]), np.array([1.4, 1.5, 1.6, 1.5])
    v_sim, v_rec = sim.var(ddof=1) / 3, rec.var(ddof=1) / 4
    # the simulated side's spread is under its rounding (0.5^2/12 = 0.0208 > 0.0011): floored;
    # the recorded side's is above its own (0.1^2/12 = 0.00083 < 0.00167): used as it is
    res = standardised_residual(sim, rec, sim_step=0.5, rec_step=0.1)
    assert res.se == pytest.approx(np.sqrt(0.5**2 / 12 + v_rec), rel=1e-12)
    assert res.se != pytest.approx(np.sqrt(v_sim + 0.5**2 / 12 + v_rec + 0.1**2 / 12), rel=1e-3)
    assert "simulated mean's error floored" in res.noise
    # a spread larger than the rounding everywhere: the floor changes nothing
    rng = np.random.default_rng(1)
    sim, rec = rng.normal(0, 1, 5), rng.normal(0.5, 2, 3)
    assert standardised_residual(sim, rec, sim_step=1e-3, rec_step=1e-3).se == standardised_residual(sim, rec).se


def test_resolution_floor_with_one_recorded_value():
    res = standardised_residual([1.0, 1.0, 1.0], [1.5], sim_step=0.3, rec_step=0.6)
    assert res.se == pytest.approx(np.sqrt(0.3**2 / 12 + 0.6**2 / 12)) and res.df == 2
    # quantised seeds and no recorded resolution given: the seed scatter standing in for the
    # recorded one is floored too
    res = standardised_residual([1.0, 1.0, 1.0], [1.5], sim_step=0.3)
    assert res.se == pytest.approx(np.sqrt(0.3**2 / 12 + 0.3**2 / 12))

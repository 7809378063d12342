"""The exact runs test against brute-force enumeration, and the decorrelation step."""
import itertools

import numpy as np
import pytest
from statsmodels.sandbox.stats.runs import runstest_1samp

from demcal.diagnose.runs import _prob_runs, decorrelation_step, runs_test


@pytest.mark.parametrize("n1,n2", [(3, 4), (5, 5), (2, 7)])
def test_exact_distribution_matches_enumeration(n1, n2):
    counts = {}
    for pos in itertools.combinations(range(n1 + n2), n1):
        s = np.full(n1 + n2, -1)
        s[list(pos)] = 1
        r = 1 + int((s[1:] != s[:-1]).sum())
        counts[r] = counts.get(r, 0) + 1
    total = sum(counts.values())
    for r in range(2, n1 + n2 + 1):
        assert _prob_runs(r, n1, n2) == pytest.approx(counts.get(r, 0) / total)


def test_clustered_signs_give_small_p_and_alternating_signs_large():
    assert runs_test([1] * 10 + [-1] * 10).p_value < 1e-4
    assert runs_test([1, -1] * 10).p_value == pytest.approx(1.0)
    assert runs_test([1.0] * 8).p_value == 1.0  # one sign only: nothing to test


def test_close_to_the_normal_approximation_for_many_points():
    rng = np.random.default_rng(0)
    x = np.sign(rng.normal(size=200))
    x[:40] = 1  # one long run
    exact = runs_test(x).p_value
    _, p_two_sided = runstest_1samp(x, cutoff=0, correction=False)
    assert exact == pytest.approx(p_two_sided / 2, rel=0.35)


def test_decorrelation_step_follows_the_noise_correlation():
    from scipy.ndimage import gaussian_filter1d
    rng = np.random.default_rng(1)
    white = rng.normal(size=(6, 400))
    assert decorrelation_step(white) == 1
    assert decorrelation_step(gaussian_filter1d(white, 5, axis=1)) > 5

"""Replicated designs analysed in seed blocks: the fitted quadratic, the block and the pure error
against an independent statsmodels formula fit with a block term."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import statsmodels.formula.api as smf
from statsmodels.stats.anova import anova_lm

from paper_digits import PAPER, RESPONSE
from demcal.stats import rsm, tables

FACTORS = ["X4", "X6", "X9", "X10"]


@pytest.fixture(scope="module")
def replicated():
    """The paper's Box-Behnken runs twice: replicate 2 is replicate 1 plus a packing offset of
    1.5 deg and a run's own scatter (sd 1), as two seeds of one setting would differ."""
    f = tables.read_factors(PAPER / "table4_bbd_factors.csv", kind="bbd")
    one = tables.read_runs(PAPER / "table5_bbd_runs.csv", f)
    rng = np.random.default_rng(4)
    two = one.copy()
    two[RESPONSE] = one[RESPONSE] + 1.5 + rng.normal(0.0, 1.0, len(one))
    runs = pd.concat([one.assign(block="1"), two.assign(block="2")], ignore_index=True)
    return runs, rsm.fit_rsm(runs, FACTORS, RESPONSE)


def formula_fit(runs):
    terms = FACTORS + [f"{a}:{b}" for i, a in enumerate(FACTORS) for b in FACTORS[i + 1:]] \
        + [f"I({x}**2)" for x in FACTORS]
    return smf.ols(f"{RESPONSE} ~ C(block, Sum) + " + " + ".join(terms), data=runs).fit()


def test_same_model_as_statsmodels_with_a_block_term(replicated):
    runs, fit = replicated
    ref = formula_fit(runs)
    assert np.isclose(fit.results.ssr, ref.ssr, rtol=1e-10)
    assert np.isclose(fit.coefficients["Intercept"], ref.params["Intercept"], rtol=1e-10)
    for a, b in (("X4", "X4"), ("X6X9", "X6:X9"), ("X9^2", "I(X9 ** 2)"), ("X10", "X10")):
        assert np.isclose(fit.coefficients[a], ref.params[b], rtol=1e-9, atol=1e-12), a
    assert np.isclose(fit.stats["block_effects"]["block[2]"], ref.params["C(block, Sum)[S.1]"] * -1, rtol=1e-9)


def test_anova_has_the_block_and_the_pure_error(replicated):
    runs, fit = replicated
    a = fit.anova.set_index("source")
    seq = anova_lm(formula_fit(runs), typ=1)       # blocks entered first: the sequential block SS
    assert np.isclose(a.loc["block", "sum_sq"], seq.loc["C(block, Sum)", "sum_sq"], rtol=1e-10)
    assert a.loc["block", "df"] == 1 and np.isnan(a.loc["block", "p"])
    # 58 runs, 25 distinct points (5 centre replicates), 2 blocks: 58 - 25 - 1 = 32 pure-error df
    assert a.loc["pure_error", "df"] == 32
    point = runs[FACTORS].astype(str).agg("|".join, axis=1)
    sat = smf.ols(f"{RESPONSE} ~ C(point) + C(block)", data=runs.assign(point=point)).fit()
    assert np.isclose(a.loc["pure_error", "sum_sq"], sat.ssr, rtol=1e-10)
    assert a.loc["residual", "df"] == 58 - 1 - 1 - 14
    assert np.isclose(a.loc["lack_of_fit", "sum_sq"] + a.loc["pure_error", "sum_sq"], a.loc["residual", "sum_sq"])
    total = a.loc["block", "sum_sq"] + a.loc["model", "sum_sq"] + a.loc["residual", "sum_sq"]
    assert np.isclose(total, a.loc["total", "sum_sq"], rtol=1e-10)


def test_partial_term_sums_of_squares_are_block_adjusted(replicated):
    runs, fit = replicated
    typ3 = anova_lm(formula_fit(runs), typ=3)
    a = fit.anova.set_index("source")
    assert np.isclose(a.loc["X9^2", "sum_sq"], typ3.loc["I(X9 ** 2)", "sum_sq"], rtol=1e-9)
    assert np.isclose(a.loc["X6X9", "sum_sq"], typ3.loc["X6:X9", "sum_sq"], rtol=1e-9)


def test_one_block_is_the_unblocked_fit():
    f = tables.read_factors(PAPER / "table4_bbd_factors.csv", kind="bbd")
    runs = tables.read_runs(PAPER / "table5_bbd_runs.csv", f)
    plain = rsm.fit_rsm(runs, FACTORS, RESPONSE)
    same = rsm.fit_rsm(runs.assign(block="1"), FACTORS, RESPONSE)
    pd.testing.assert_frame_equal(plain.anova, same.anova)
    assert "n_blocks" not in same.stats


def test_block_is_not_a_factor_name():
    assert "reserved" in rsm.factor_name_problem("block")

"""A replicated Plackett-Burman screen analysed in seed blocks (screening.replicates): effects,
block, lack of fit and pure error against an independent statsmodels formula fit, and the run
table's seeds (common random numbers across the points of one replicate)."""
from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import statsmodels.formula.api as smf
from statsmodels.stats.anova import anova_lm

from paper_digits import PAPER, RESPONSE
from demcal.config import load_config
from demcal.design.run_table import pb_design
from demcal.paths import CONFIG_DIR
from demcal.stats import screening, tables
from demcal.stats.reanalysis import reanalyze

FACTORS = [f"X{i}" for i in range(1, 11)]


@pytest.fixture(scope="module")
def replicated():
    """The paper's 12 PB runs three times: replicates 2 and 3 carry a packing offset (+2.0, -1.0 deg)
    and a run's own scatter (sd 0.8), as three seeds of the same settings would."""
    f = tables.read_factors(PAPER / "table1_pb_factors.csv", kind="pb")
    one = tables.read_runs(PAPER / "table2_pb_runs.csv", f)
    rng = np.random.default_rng(7)
    reps = [one.assign(block="1")]
    for b, offset in (("2", 2.0), ("3", -1.0)):
        reps.append(one.assign(block=b, **{RESPONSE: one[RESPONSE] + offset + rng.normal(0, 0.8, len(one))}))
    runs = pd.concat(reps, ignore_index=True)
    return runs, screening.analyse_screening(runs, FACTORS, RESPONSE)


def formula_fit(runs):
    return smf.ols(f"{RESPONSE} ~ C(block, Sum) + " + " + ".join(FACTORS), data=runs).fit()


def test_effects_and_p_values_as_statsmodels_with_a_block_term(replicated):
    runs, sc = replicated
    ref = formula_fit(runs)
    t = sc.table.set_index("factor")
    typ3 = anova_lm(ref, typ=3)
    assert sc.residual_df == 36 - 1 - 2 - 10 == int(ref.df_resid)
    assert np.isclose(sc.residual_ss, ref.ssr, rtol=1e-10)
    for x in FACTORS:
        assert np.isclose(t.loc[x, "effect"], ref.params[x], rtol=1e-9, atol=1e-12)
        assert np.isclose(t.loc[x, "sum_sq"], typ3.loc[x, "sum_sq"], rtol=1e-9)
        assert np.isclose(t.loc[x, "p"], typ3.loc[x, "PR(>F)"], rtol=1e-7)
    # every replicate a full PB: the block-adjusted SS is still N x effect^2
    assert np.allclose(t["sum_sq"], 36 * t["effect"] ** 2, rtol=1e-9)


def test_block_lack_of_fit_and_pure_error(replicated):
    runs, sc = replicated
    b = sc.blocks
    seq = anova_lm(formula_fit(runs), typ=1)
    assert b["n_blocks"] == 3 and b["block_df"] == 2
    assert np.isclose(b["block_sum_sq"], seq.loc["C(block, Sum)", "sum_sq"], rtol=1e-10)
    assert b["block_effects"]["2"] > b["block_effects"]["1"] > b["block_effects"]["3"]  # +2, 0, -1 deg
    assert np.isclose(sum(b["block_effects"].values()), 0.0, atol=1e-9)
    point = runs[FACTORS].astype(str).agg("|".join, axis=1)
    sat = smf.ols(f"{RESPONSE} ~ C(point) + C(block)", data=runs.assign(point=point)).fit()
    assert b["pure_error_df"] == 36 - 12 - 2 == int(sat.df_resid)
    assert np.isclose(b["pure_error_sum_sq"], sat.ssr, rtol=1e-10)
    assert b["lack_of_fit_df"] == 1  # the PB-12 dummy column: aliased interactions
    assert np.isclose(b["lack_of_fit_sum_sq"] + b["pure_error_sum_sq"], sc.residual_ss)


def test_one_block_is_the_paper_analysis():
    f = tables.read_factors(PAPER / "table1_pb_factors.csv", kind="pb")
    one = tables.read_runs(PAPER / "table2_pb_runs.csv", f)
    plain = screening.analyse_screening(one, FACTORS, RESPONSE)
    single = screening.analyse_screening(one.assign(block="1"), FACTORS, RESPONSE)
    pd.testing.assert_frame_equal(plain.table, single.table)
    assert plain.blocks == single.blocks == {} and plain.method == "residual"


def test_replicated_screen_seeds_and_reanalysis(tmp_path):
    cfg = load_config(CONFIG_DIR / "tiny.yaml")
    cfg["screening"]["replicates"] = 2
    d = pb_design(cfg)
    assert len(d) == 16 and list(d["block"]) == [1] * 8 + [2] * 8
    base = cfg["screening"]["seed_base"]
    assert set(d.loc[d["block"] == 1, "seed"]) == {base + 1} and set(d.loc[d["block"] == 2, "seed"]) == {base + 2}
    names = cfg["screening"]["factors"]
    assert (d.loc[d["block"] == 1, names].to_numpy() == d.loc[d["block"] == 2, names].to_numpy()).all()
    # the run table a study writes (run, block, coded factors, response) through `reanalyze`
    rng = np.random.default_rng(1)
    runs = d[["run", "block"] + names].assign(**{RESPONSE: 30 + 3 * d[names[0]] + 2.0 * (d["block"] == 2)
                                                  + rng.normal(0, 0.5, len(d))})
    runs.to_csv(tmp_path / "runs.csv", index=False)
    pd.DataFrame([{"factor": n, "parameter": "p", "pair": "A-B", "low": 0, "high": 1, "unit": "-"} for n in names]) \
        .to_csv(tmp_path / "factors.csv", index=False)
    reanalyze(pb_runs=tmp_path / "runs.csv", pb_factors=tmp_path / "factors.csv", out_dir=tmp_path / "out",
              plots=False)
    s = json.loads((tmp_path / "out" / "pb_summary.json").read_text())
    assert s["n_blocks"] == 2 and s["pure_error_df"] == 16 - 8 - 1 and s["error_estimate"] == "residual, blocked"
    assert 1.0 < s["block_effects"]["2"] - s["block_effects"]["1"] < 3.0

"""Table 3 of the paper from Table 2 (corrected X1), and Lenth's PSE for saturated designs."""
import numpy as np
import pandas as pd
import pytest

from paper_digits import PAPER, RESPONSE, assert_printed, read_printed
from demcal.stats import designs, screening, tables


@pytest.fixture(scope="module")
def result():
    f = tables.read_factors(PAPER / "table1_pb_factors.csv")
    runs = tables.read_runs(PAPER / "table2_pb_runs.csv", f)
    return screening.analyse_screening(runs, list(f["factor"]), RESPONSE)


def test_table3_every_number(result):
    printed = read_printed("table3_pb_significance.csv").set_index("factor")
    got = result.table.set_index("factor")
    assert list(got.index) == list(printed.index)
    for fac, row in printed.iterrows():
        for col in ("effect", "mean_square", "F", "p"):
            assert_printed(got.loc[fac, col], row[col], f"{fac} {col}")
        assert got.loc[fac, "significance_order"] == int(row["significance_order"]), fac
    assert result.residual_df == 1 and result.method == "residual"


def test_written_csv_matches_table3(reanalysis):
    out, _ = reanalysis
    written = pd.read_csv(out / "pb_significance.csv")
    assert list(written.columns) == ["factor", "effect", "mean_square", "F", "p", "significance_order"]
    printed = read_printed("table3_pb_significance.csv")
    for (_, w), (_, p) in zip(written.iterrows(), printed.iterrows()):
        assert w["factor"] == p["factor"]
        for col in ("effect", "mean_square", "F", "p"):
            assert_printed(w[col], p[col], f"{p['factor']} {col}")
        assert int(w["significance_order"]) == int(p["significance_order"])
    assert (out / "pb_pareto.png").stat().st_size > 0 and (out / "pb_half_normal.png").stat().st_size > 0


def test_effect_is_half_the_high_low_difference(result):
    f = tables.read_factors(PAPER / "table1_pb_factors.csv")
    runs = tables.read_runs(PAPER / "table2_pb_runs.csv", f)
    for fac in f["factor"]:
        y = runs[RESPONSE]
        diff = y[runs[fac] > 0].mean() - y[runs[fac] < 0].mean()
        assert np.isclose(result.table.set_index("factor").loc[fac, "effect"], diff / 2)


def test_lenth_pse_by_hand():
    c = np.array([10.0, -8.0, 0.5, -0.3, 0.2, 0.1, -0.4])
    s0 = 1.5 * np.median(np.abs(c))                      # 0.6
    small = np.abs(c)[np.abs(c) < 2.5 * s0]              # drops 10 and 8
    assert np.isclose(screening.lenth_pse(c), 1.5 * np.median(small))


def test_saturated_design_uses_lenth():
    d = designs.plackett_burman(11, 12)
    rng = np.random.default_rng(1)
    d[RESPONSE] = 5 + 3 * d["X1"] - 2 * d["X2"] + rng.normal(0, 0.1, len(d))
    r = screening.analyse_screening(d, designs.factor_names(11), RESPONSE)
    assert r.method == "lenth" and r.residual_df == 0
    t = r.table.set_index("factor")
    assert t.loc["X1", "significance_order"] == 1 and t.loc["X2", "significance_order"] == 2
    assert t.loc["X1", "p"] < 0.01 and t.loc["X5", "p"] > 0.05

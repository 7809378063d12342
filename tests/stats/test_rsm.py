"""Tables 6 and 7, Eqs. 2 and 3 and the published fit statistics, from Table 5 (run 24 = 40.68)."""
import json

import numpy as np
import pandas as pd
import pytest

from paper_digits import PAPER, PAPER_DROP, RESPONSE, assert_printed, read_printed
from demcal.errors import UserError
from demcal.stats import rsm, tables


def _check_anova(anova: pd.DataFrame, printed_name: str):
    printed = read_printed(printed_name)
    got = anova.set_index("source")
    assert list(got.index) == list(printed["source"]), "same sources in the same order"
    for _, row in printed.iterrows():
        for col in ("sum_sq", "df", "mean_square", "F", "p"):
            if row[col] != "":
                assert_printed(float(got.loc[row["source"], col]), row[col], f"{row['source']} {col}")


def test_table6_full_anova(bbd):
    _check_anova(bbd["full"].anova, "table6_anova_full.csv")


def test_table7_reduced_anova(bbd):
    _check_anova(bbd["reduced"].anova, "table7_anova_reduced.csv")


def test_partial_ss_not_sequential(bbd):
    # the brief's check: X9^2 is 16.58 in the full model and 12.18 in the reduced one (Type III SS)
    a_full = bbd["full"].anova.set_index("source")
    a_red = bbd["reduced"].anova.set_index("source")
    assert_printed(a_full.loc["X9^2", "sum_sq"], "16.58")
    assert_printed(a_red.loc["X9^2", "sum_sq"], "12.18")


@pytest.mark.parametrize("label", ["full_model", "reduced_model"])
def test_equation_coefficients(bbd, study, label):
    fit = bbd["full" if label == "full_model" else "reduced"]
    printed = study["box_behnken"][label]["coefficients"]
    assert set(printed) == set(fit.coefficients.index)
    for term, text in printed.items():
        assert_printed(fit.coefficients[term], text, f"{label} {term}")


@pytest.mark.parametrize("label,stat", [
    ("full_model", "R2"), ("full_model", "R2_adj"), ("full_model", "CV_percent"),
    ("full_model", "adequate_precision"), ("full_model", "lack_of_fit_p"),
    ("reduced_model", "adequate_precision"), ("reduced_model", "lack_of_fit_p")])
def test_published_statistics(bbd, study, label, stat):
    fit = bbd["full" if label == "full_model" else "reduced"]
    assert_printed(fit.stats[stat], study["box_behnken"][label][stat], f"{label} {stat}")


def test_written_outputs_match_paper(reanalysis, study):
    out, _ = reanalysis
    for name, printed in (("bbd_anova_full.csv", "table6_anova_full.csv"),
                          ("bbd_anova_reduced.csv", "table7_anova_reduced.csv")):
        written = pd.read_csv(out / name)
        assert list(written.columns) == ["source", "sum_sq", "df", "mean_square", "F", "p"]
        _check_anova(written, printed)
    models = json.loads((out / "bbd_models.json").read_text())
    for key, label in (("full", "full_model"), ("reduced", "reduced_model")):
        for term, text in study["box_behnken"][label]["coefficients"].items():
            assert_printed(models[key]["coefficients"][term], text, f"json {key} {term}")
        for stat, text in study["box_behnken"][label].items():
            if stat != "coefficients":
                assert_printed(models[key][stat], text, f"json {key} {stat}")
        for k in ("R2", "R2_adj", "R2_pred", "CV_percent", "adequate_precision", "lack_of_fit_p",
                  "std_dev", "mean", "terms", "coefficients_actual", "equation_actual"):
            assert k in models[key]
    assert models["reduced"]["removed_terms"] == PAPER_DROP.split(",")
    for pair in ("X6_X9", "X6_X10", "X9_X10"):   # the paper's Fig. 3 a-c
        assert (out / f"bbd_reduced_surface_{pair}.png").stat().st_size > 0
    for diag in ("normal_residuals", "residuals_vs_predicted", "residuals_vs_run", "predicted_vs_actual",
                 "cooks_distance", "leverage", "box_cox"):
        assert (out / f"bbd_reduced_{diag}.png").stat().st_size > 0


def test_statistics_definitions(bbd):
    fit = bbd["reduced"]
    y = bbd["runs"][RESPONSE].to_numpy()
    a = fit.anova.set_index("source")
    mse = a.loc["residual", "mean_square"]
    assert np.isclose(fit.stats["std_dev"], np.sqrt(mse))
    assert np.isclose(fit.stats["mean"], y.mean())
    assert np.isclose(a.loc["residual", "sum_sq"], a.loc["lack_of_fit", "sum_sq"] + a.loc["pure_error", "sum_sq"])
    assert np.isclose(a.loc["total", "sum_sq"], a.loc["model", "sum_sq"] + a.loc["residual", "sum_sq"])
    # PRESS by brute-force leave-one-out
    runs = bbd["runs"]
    press = 0.0
    for i in range(len(runs)):
        sub = runs.drop(index=runs.index[i])
        f = rsm.fit_rsm(sub, fit.factors, RESPONSE, fit.terms)
        press += (y[i] - f.predict(runs.iloc[[i]])[0]) ** 2
    assert np.isclose(fit.stats["PRESS"], press)
    assert np.isclose(fit.stats["R2_pred"], 1 - press / a.loc["total", "sum_sq"])


def test_actual_equation_gives_same_predictions(bbd):
    fit, factors = bbd["reduced"], bbd["factors"]
    coef = rsm.actual_equation(fit, factors)
    rng = np.random.default_rng(3)
    coded = pd.DataFrame(rng.uniform(-1, 1, (20, 4)), columns=fit.factors)
    f = factors.set_index("factor")
    actual = {x: f.loc[x, "center"] + coded[x] * (f.loc[x, "high"] - f.loc[x, "low"]) / 2 for x in fit.factors}
    y = sum(c * (np.prod([actual[x] for x in rsm.term_factors(t)], axis=0) if t != "Intercept" else 1)
            for t, c in coef.items())
    assert np.allclose(y, fit.predict(coded))


def test_backward_elimination_rule(bbd):
    red, removed = rsm.backward_eliminate(bbd["runs"], bbd["full"], alpha=0.1, hierarchy=True)
    assert removed and set(removed).isdisjoint(red.terms)
    p = red.anova.set_index("source")["p"]
    for t in red.terms:  # every remaining term is significant or kept for hierarchy
        assert p[t] <= 0.1 or rsm._blocked(t, red.terms), t
    # no-hierarchy variant never keeps a term with p > alpha
    red2, _ = rsm.backward_eliminate(bbd["runs"], bbd["full"], alpha=0.1, hierarchy=False)
    assert (red2.anova.set_index("source").loc[red2.terms, "p"] <= 0.1).all()


def test_term_names_normalised_and_checked(bbd):
    names = list(bbd["factors"]["factor"])
    assert rsm.normalise_term("x6*x4", names) == "X4X6"
    assert rsm.normalise_term("X9**2", names) == "X9^2"
    assert rsm.normalise_term("X10:X10", names) == "X10^2"
    with pytest.raises(UserError, match="X5"):
        rsm.normalise_term("X5", names)
    with pytest.raises(UserError, match="not in the model"):
        rsm.drop_terms(bbd["runs"], bbd["reduced"], ["X4"])


def test_as_printed_run24_misses_table6():
    # the transcription fault: 41.68 must NOT reproduce the printed X6X10 sum of squares
    f = tables.read_factors(PAPER / "table4_bbd_factors.csv", kind="bbd")
    runs = tables.read_runs(PAPER / "table5_bbd_runs_as_printed.csv", f)
    fit = rsm.fit_rsm(runs, list(f["factor"]), RESPONSE)
    with pytest.raises(AssertionError):
        assert_printed(fit.anova.set_index("source").loc["X6X10", "sum_sq"], "19.40")


def test_box_cox_reports_interval(bbd):
    bc = rsm.box_cox(bbd["reduced"], bbd["runs"])
    assert bc["applicable"] and bc["ci_low"] <= bc["best_lambda"] <= bc["ci_high"]

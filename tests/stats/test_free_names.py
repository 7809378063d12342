"""Factor ids may be any identifier (e_rr, mu_s_RRS), with terms named a, a:b, a^2; X-numbered
factors keep the paper's names (X4, X4X6, X4^2).  The paper's tables with the factors renamed must
give the same numbers, term for term."""
import json
import re

import numpy as np
import pandas as pd
import pytest

from paper_digits import PAPER, PAPER_DROP, RESPONSE, assert_printed
from demcal.cli import main
from demcal.errors import UserError
from demcal.stats import rsm, tables

# PB factors of Table 1 as identifiers; the BBD ones (X4, X6, X9, X10) as the brief names them
PB_MAP = {"X1": "e_rh", "X2": "mus_rh", "X3": "mur_rh", "X4": "e_rr", "X5": "mus_rr", "X6": "mur_rr",
          "X7": "mus_rs", "X8": "mur_rs", "X9": "gamma_rr", "X10": "gamma_rh"}
BBD_MAP = {x: PB_MAP[x] for x in ("X4", "X6", "X9", "X10")}
FREE = list(BBD_MAP.values())
FREE_DROP = "e_rr,e_rr:mur_rr,e_rr:gamma_rr,e_rr:gamma_rh,e_rr^2,mur_rr^2"   # = PAPER_DROP
NUMERIC = ["sum_sq", "df", "mean_square", "F", "p"]


def _renamed(src, dst, mapping):
    """Copy of a paper CSV with every whole-word X-number renamed (X1 never touches X10)."""
    text = re.sub(r"\bX\d+\b", lambda m: mapping.get(m.group(0), m.group(0)), src.read_text())
    dst.write_text(text)
    return dst


def _map_term(term: str) -> str:
    return rsm.term_name(tuple(BBD_MAP[f] for f in rsm.term_factors(term)), FREE)


@pytest.fixture(scope="module")
def free_tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("free_tables")
    return {"pb_runs": _renamed(PAPER / "table2_pb_runs.csv", d / "pb_runs.csv", PB_MAP),
            "pb_factors": _renamed(PAPER / "table1_pb_factors.csv", d / "pb_factors.csv", PB_MAP),
            "bbd_runs": _renamed(PAPER / "table5_bbd_runs.csv", d / "bbd_runs.csv", BBD_MAP),
            "bbd_factors": _renamed(PAPER / "table4_bbd_factors.csv", d / "bbd_factors.csv", BBD_MAP)}


@pytest.fixture(scope="module")
def free_bbd(free_tables):
    factors = tables.read_factors(free_tables["bbd_factors"], kind="bbd")
    runs = tables.read_runs(free_tables["bbd_runs"], factors)
    assert list(factors["factor"]) == FREE
    return {"factors": factors, "runs": runs, "full": rsm.fit_rsm(runs, FREE, RESPONSE)}


def _assert_same_fit(free: rsm.RSMFit, legacy: rsm.RSMFit):
    """Same terms (mapped by name), same ANOVA rows and numbers, same coefficients and statistics."""
    assert free.terms == [_map_term(t) for t in legacy.terms]
    a_free, a_x = free.anova.set_index("source"), legacy.anova.set_index("source")
    assert list(a_free.index) == [_map_term(s) if s in legacy.terms else s for s in a_x.index]
    np.testing.assert_allclose(a_free[NUMERIC].to_numpy(float), a_x[NUMERIC].to_numpy(float),
                               rtol=1e-12, atol=0, equal_nan=True)
    assert list(free.coefficients.index) == ["Intercept"] + free.terms
    for t, b in legacy.coefficients.items():
        assert free.coefficients[t if t == "Intercept" else _map_term(t)] == pytest.approx(b, rel=1e-12)
    for k, v in legacy.stats.items():
        assert free.stats[k] == pytest.approx(v, rel=1e-12, nan_ok=True), k


# ----------------------------------------------------------------------------- (a) same numbers

def test_full_model_with_free_names_matches_x_names(free_bbd, bbd):
    full = free_bbd["full"]
    assert full.terms == ["e_rr", "mur_rr", "gamma_rr", "gamma_rh",
                          "e_rr:mur_rr", "e_rr:gamma_rr", "e_rr:gamma_rh", "mur_rr:gamma_rr",
                          "mur_rr:gamma_rh", "gamma_rr:gamma_rh",
                          "e_rr^2", "mur_rr^2", "gamma_rr^2", "gamma_rh^2"]
    _assert_same_fit(full, bbd["full"])
    a = full.anova.set_index("source")
    assert_printed(a.loc["gamma_rr^2", "sum_sq"], "16.58")     # Table 6, X9^2
    assert_printed(a.loc["mur_rr:gamma_rh", "sum_sq"], "19.40")  # Table 6, X6X10


def test_actual_equation_and_text_with_free_names(free_bbd, bbd):
    fit, legacy = free_bbd["full"], bbd["full"]
    free_eq = rsm.actual_equation(fit, free_bbd["factors"])
    x_eq = rsm.actual_equation(legacy, bbd["factors"])
    assert list(free_eq) == ["Intercept"] + fit.terms
    for t, c in x_eq.items():
        assert free_eq[t if t == "Intercept" else _map_term(t)] == pytest.approx(c, rel=1e-12)
    text = rsm.equation_text({k: float(v) for k, v in fit.coefficients.items()}, RESPONSE)
    x_text = rsm.equation_text({k: float(v) for k, v in legacy.coefficients.items()}, RESPONSE)
    assert "*mur_rr*gamma_rh" in text and "*gamma_rr^2" in text and ":" not in text
    assert text == re.sub(r"X\d+", lambda m: BBD_MAP[m.group(0)], x_text)


def test_backward_elimination_with_free_names(free_bbd, bbd):
    red, removed = rsm.backward_eliminate(free_bbd["runs"], free_bbd["full"])
    red_x, removed_x = rsm.backward_eliminate(bbd["runs"], bbd["full"])
    assert removed == [_map_term(t) for t in removed_x] and "e_rr:gamma_rr" in removed
    _assert_same_fit(red, red_x)


# ----------------------------------------------------------------------------- (b) (c) drop lists

def test_drop_in_new_notation_equals_x_notation(free_bbd, bbd):
    free = rsm.drop_terms(free_bbd["runs"], free_bbd["full"], "e_rr,e_rr:mur_rr,e_rr^2".split(","))
    legacy = rsm.drop_terms(bbd["runs"], bbd["full"], "X4,X4X6,X4^2".split(","))
    assert "e_rr:mur_rr" not in free.terms and "e_rr:gamma_rr" in free.terms
    _assert_same_fit(free, legacy)


def test_paper_drop_in_any_new_spelling_gives_table7(free_bbd, bbd):
    spelled = ["e_rr", "mur_rr*e_rr", "gamma_rr:e_rr", "E_RR*gamma_rh", "e_rr**2", "mur_rr*mur_rr"]
    assert [rsm.normalise_term(t, FREE) for t in spelled] == FREE_DROP.split(",")
    free = rsm.drop_terms(free_bbd["runs"], free_bbd["full"], spelled)
    _assert_same_fit(free, bbd["reduced"])
    assert_printed(free.anova.set_index("source").loc["gamma_rr^2", "sum_sq"], "12.18")  # Table 7


def test_legacy_notation_keeps_working(bbd):
    names = list(bbd["factors"]["factor"])
    assert rsm.quadratic_terms(names) == ["X4", "X6", "X9", "X10", "X4X6", "X4X9", "X4X10", "X6X9", "X6X10",
                                          "X9X10", "X4^2", "X6^2", "X9^2", "X10^2"]
    for text, canonical in [("X4X6", "X4X6"), ("X6X4", "X4X6"), ("X4:X6", "X4X6"), ("x6*x4", "X4X6"),
                            ("X4^2", "X4^2"), ("x4^2", "X4^2"), ("X4X4", "X4^2"), ("X4**2", "X4^2"),
                            ("X4*X4", "X4^2"), ("x10", "X10")]:
        assert rsm.normalise_term(text, names) == canonical, text
    legacy = rsm.drop_terms(bbd["runs"], bbd["full"], ["X4X6", "X4^2"])
    assert legacy.terms == [t for t in bbd["full"].terms if t not in ("X4X6", "X4^2")]
    same = rsm.drop_terms(bbd["runs"], bbd["full"], ["x4:x6", "X4X4"])
    assert same.terms == legacy.terms
    assert same.stats["R2"] == legacy.stats["R2"] != bbd["full"].stats["R2"]


def test_term_names_round_trip_and_mixed_factors():
    for factors in (FREE, ["X4", "X6", "X10"], ["X4", "fs", "mu_s_RRS"]):
        for t in rsm.quadratic_terms(factors):
            assert rsm.term_name(rsm.term_factors(t), factors) == t
    # one non-X factor switches the whole model to a:b, so X4X6 can never mean two things
    assert rsm.quadratic_terms(["X4", "X6", "fs"])[3:6] == ["X4:X6", "X4:fs", "X6:fs"]
    assert rsm.normalise_term("X4X6", ["X4", "X6", "fs"]) == "X4:X6"
    assert rsm.term_factors("e_rr:mur_rr") == ("e_rr", "mur_rr")
    assert rsm.term_factors("gamma_rr^2") == ("gamma_rr", "gamma_rr")
    assert rsm.term_factors("X4X10") == ("X4", "X10")
    assert rsm.term_factors("mu_s_RRS") == ("mu_s_RRS",)


# ----------------------------------------------------------------------------- (d) refusals

@pytest.mark.parametrize("name,msg", [
    ("X1X2", "reads as the interaction X1 x X2"), ("x4x6", "reads as the interaction X4 x X6"),
    ("e:rr", "contains ':'"), ("e*rr", "contains '*'"), ("e^2", "contains '^'"),
    ("1e", "must be an identifier"), ("mu-s", "must be an identifier"),
    ("Intercept", "reserved"), ("run", "run-number column")])
def test_refused_factor_names_name_file_row_and_fix(tmp_path, name, msg):
    src = (PAPER / "table4_bbd_factors.csv").read_text().replace("X4,", f"{name},", 1)
    path = tmp_path / "factors.csv"
    path.write_text(src)
    with pytest.raises(UserError) as e:
        tables.read_factors(path, kind="bbd")
    text = str(e.value)
    assert f"{path}, row 1 (line 2), column 'factor'" in text and f"'{name}'" in text and msg in text
    assert "rename" in text or "identifier" in text


def test_factor_named_like_the_response_refused(tmp_path, free_tables):
    f = _renamed(free_tables["bbd_factors"], tmp_path / "f.csv", {})
    f.write_text(f.read_text().replace("gamma_rh,", "angle,"))
    r = tmp_path / "r.csv"
    r.write_text(free_tables["bbd_runs"].read_text().replace("gamma_rh,", "angle,"))
    with pytest.raises(UserError, match="'angle' is also a factor"):
        tables.read_runs(r, tables.read_factors(f, kind="bbd"), response="angle")


@pytest.mark.parametrize("term,msg", [
    ("foo", "'foo' is not a factor"),
    ("e_rr:foo", "'foo' is not a factor"),
    ("X4X6", "'X4' is not a factor"),        # read as X4 x X6: neither is a factor here
    ("e_rr:mur_rr:gamma_rr", "only linear, two-factor and squared"),
    ("e_rr^3", "only power"),
    ("e_rr*", "missing"),
])
def test_refused_terms_list_factors_and_notation(free_bbd, term, msg):
    with pytest.raises(UserError) as e:
        rsm.normalise_term(term, FREE)
    text = str(e.value)
    assert f"term '{term}'" in text and msg in text
    assert "factors are e_rr, mur_rr, gamma_rr, gamma_rh" in text
    assert "e_rr:mur_rr (or e_rr*mur_rr)" in text and "e_rr^2" in text


def test_case_insensitive_match_must_be_unique():
    assert rsm.normalise_term("ab", ["AB", "ab", "c"]) == "ab"       # exact first
    assert rsm.normalise_term("C^2", ["AB", "ab", "c"]) == "c^2"     # unique ignoring case
    with pytest.raises(UserError, match="'Ab' matches AB and ab when case is ignored"):
        rsm.normalise_term("Ab", ["AB", "ab", "c"])


def test_cli_refuses_bad_drop_term(free_tables, tmp_path, capsys):
    rc = main(["reanalyze", "--bbd-runs", str(free_tables["bbd_runs"]), "--bbd-factors",
               str(free_tables["bbd_factors"]), "--drop", "e_rr,X4X6", "--no-plots", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and "term 'X4X6'" in err and "factors are e_rr, mur_rr, gamma_rr, gamma_rh" in err


# ----------------------------------------------------------------------------- (e) end to end

def test_reanalyze_end_to_end_with_free_names(free_tables, reanalysis, tmp_path, capsys):
    """The paper's four tables with identifiers for factors, through the CLI: the same numbers as
    the X-named run (conftest ``reanalysis``), with the terms named a:b and a^2."""
    out = tmp_path / "re"
    rc = main(["reanalyze", "--pb-runs", str(free_tables["pb_runs"]), "--pb-factors", str(free_tables["pb_factors"]),
               "--bbd-runs", str(free_tables["bbd_runs"]), "--bbd-factors", str(free_tables["bbd_factors"]),
               "--drop", "e_rr, e_rr*mur_rr, e_rr:gamma_rr, e_rr:gamma_rh, e_rr**2, mur_rr^2",
               "--target", "37.36", "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    x_out, _ = reanalysis

    pb, pb_x = pd.read_csv(out / "pb_significance.csv"), pd.read_csv(x_out / "pb_significance.csv")
    assert list(pb["factor"]) == [PB_MAP[f] for f in pb_x["factor"]]
    num = ["effect", "mean_square", "F", "p", "significance_order"]
    np.testing.assert_allclose(pb[num].to_numpy(float), pb_x[num].to_numpy(float), rtol=1e-12)
    assert pb.set_index("factor").loc["gamma_rr", "significance_order"] == 1   # X9 first, Table 3

    m = json.loads((out / "bbd_models.json").read_text())
    m_x = json.loads((x_out / "bbd_models.json").read_text())
    red, red_x = m["reduced"], m_x["reduced"]
    assert red["removed_terms"] == FREE_DROP.split(",")
    assert red["terms"] == [_map_term(t) for t in red_x["terms"]]
    assert {"mur_rr:gamma_rr", "mur_rr:gamma_rh", "gamma_rr:gamma_rh", "gamma_rr^2", "gamma_rh^2"} <= set(red["terms"])
    for key in ("coefficients", "coefficients_actual"):
        for t, c in red_x[key].items():
            assert red[key][t if t == "Intercept" else _map_term(t)] == pytest.approx(c, rel=1e-12)
    for k in ("R2", "R2_adj", "R2_pred", "adequate_precision", "lack_of_fit_p"):
        assert red[k] == pytest.approx(red_x[k], rel=1e-12)
    assert red["equation_coded"] == re.sub(r"X\d+", lambda mm: BBD_MAP[mm.group(0)], red_x["equation_coded"])
    assert "*mur_rr*gamma_rh" in red["equation_coded"]

    sol, sol_x = pd.read_csv(out / "optimum_solutions.csv"), pd.read_csv(x_out / "optimum_solutions.csv")
    renamed = [re.sub(r"X\d+", lambda mm: BBD_MAP[mm.group(0)], c) for c in sol_x.columns]
    assert list(sol.columns) == renamed and "coded_gamma_rh" in sol.columns and len(sol) == len(sol_x) > 1
    np.testing.assert_allclose(sol.to_numpy(float), sol_x.to_numpy(float), rtol=1e-9, atol=1e-12)
    assert np.allclose(sol[f"predicted_{RESPONSE}"], 37.36, atol=0.1)
    note = (out / "optimum_note.txt").read_text()
    assert "e_rr has no term in the model" in note
    for pair in ("mur_rr_gamma_rr", "mur_rr_gamma_rh", "gamma_rr_gamma_rh"):   # Fig. 3 a-c
        assert (out / f"bbd_reduced_surface_{pair}.png").stat().st_size > 0

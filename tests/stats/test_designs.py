"""Design generators, validation, coding and run order."""
import numpy as np
import pandas as pd
import pytest

from paper_digits import PAPER
from demcal.errors import UserError
from demcal.stats import designs, rsm, tables


@pytest.mark.parametrize("n", [8, 12, 16, 20, 24])
def test_pb_classic_orthogonal_balanced(n):
    d = designs.plackett_burman(n - 1, n)
    x = d.to_numpy(dtype=float)
    assert x.shape == (n, n - 1)
    assert np.array_equal(x.T @ x, n * np.eye(n - 1)), "orthogonal columns"
    assert (x.sum(axis=0) == 0).all(), "balanced columns"
    gen = [1 if c == "+" else -1 for c in designs.PB_GENERATORS[n]]
    assert list(x[0]) == gen and (x[-1] == -1).all(), "published generator first, all -1 last"
    assert list(x[1]) == list(np.roll(gen, 1)), "cyclic rows"
    assert designs.check_design(d, "pb").ok


def test_pb_factors_first_rest_dummies():
    d = designs.plackett_burman(10)
    assert len(d) == 12 and list(d.columns) == designs.factor_names(10) + ["D1"]
    with pytest.raises(UserError):
        designs.plackett_burman(30)
    with pytest.raises(UserError):
        designs.plackett_burman(5, 10)


@pytest.mark.parametrize("k,runs", [(3, 17), (4, 29), (5, 46), (6, 54), (7, 62)])
def test_bbd_run_counts_and_estimability(k, runs):
    d = designs.box_behnken(k)
    assert len(d) == runs
    assert designs.check_design(d, "bbd").ok
    X = rsm.model_matrix(d, rsm.quadratic_terms(list(d.columns)))
    assert np.linalg.matrix_rank(X.to_numpy()) == X.shape[1], "full quadratic model estimable"
    edge = d[(d != 0).any(axis=1)]
    # classic BBD: every edge run has 2 (k <= 5) or 3 (k = 6, 7) factors at +-1
    assert set((edge != 0).sum(axis=1)) == {2 if k <= 5 else 3}


def test_bbd_centre_points_configurable():
    assert len(designs.box_behnken(4, center=5)) == 29
    assert len(designs.box_behnken(4, center=3)) == 27
    assert len(designs.box_behnken(3, center=0)) == 12


def test_bbd_matches_paper_table5_as_a_set():
    f = tables.read_factors(PAPER / "table4_bbd_factors.csv", kind="bbd")
    runs = tables.read_runs(PAPER / "table5_bbd_runs.csv", f)
    ours = designs.box_behnken(4, center=5, names=list(f["factor"]))
    key = lambda d: sorted(map(tuple, d.to_numpy(dtype=float)))  # noqa: E731
    assert key(ours) == key(runs[list(f["factor"])])


def test_pydoe3_differs_from_classic_where_documented():
    from pyDOE3 import bbdesign, pbdesign
    assert len(bbdesign(6, center=0)) == 60 and len(designs.box_behnken(6, center=0)) == 48
    assert len(bbdesign(7, center=0)) == 84 and len(designs.box_behnken(7, center=0)) == 56
    assert (pbdesign(11)[-1] == 1).all()  # pyDOE3's extra row is all +1, the classic one all -1


@pytest.mark.parametrize("k", [2, 3, 4, 5])
def test_ccd_alpha_and_runs(k):
    face = designs.central_composite(k, "face", center=6)
    rot = designs.central_composite(k, "rotatable", center=6)
    assert len(face) == len(rot) == 2 ** k + 2 * k + 6
    assert np.isclose(face.abs().max().max(), 1.0)
    assert np.isclose(rot.abs().max().max(), (2 ** k) ** 0.25)
    assert np.isclose(designs.ccd_alpha(k, "rotatable"), (2 ** k) ** 0.25)
    assert designs.check_design(face, "ccd").ok and designs.check_design(rot, "ccd").ok


def test_coded_actual_round_trip():
    f = tables.read_factors(PAPER / "table4_bbd_factors.csv", kind="bbd")
    coded = designs.box_behnken(4, names=list(f["factor"])).astype(float)
    actual = designs.coded_to_actual(coded, f)
    assert np.allclose(sorted(actual["X9"].unique()), [0.5, 1.0, 1.5])
    assert np.allclose(designs.actual_to_coded(actual, f).to_numpy(), coded.to_numpy())


def test_randomise_reproducible():
    d = designs.box_behnken(4)
    a, b, c = designs.randomise(d, 7), designs.randomise(d, 7), designs.randomise(d, 8)
    pd.testing.assert_frame_equal(a, b)
    assert not a["std_order"].equals(c["std_order"])
    assert sorted(a["std_order"]) == list(range(1, len(d) + 1))
    assert (a.drop(columns=["run", "std_order"]).to_numpy() == d.iloc[a["std_order"] - 1].to_numpy()).all()


def test_validation_names_offending_columns():
    printed = pd.read_csv(PAPER / "table2_pb_runs_as_printed.csv")
    with pytest.raises(UserError, match="columns X1 and X6 are identical"):
        designs.validate_design(printed, "pb", designs.factor_names(10), source="t2")
    d = designs.plackett_burman(7, 8)
    d.loc[0, "X3"] = -d.loc[0, "X3"]             # breaks balance and orthogonality of X3
    msg = "; ".join(designs.check_design(d, "pb").problems)
    assert "X3" in msg and "balanced" in msg and "orthogonal" in msg
    d = designs.box_behnken(3).astype(float)
    d.loc[0, "X2"] = 0.5
    assert "X2" in "; ".join(designs.check_design(d, "bbd").problems)

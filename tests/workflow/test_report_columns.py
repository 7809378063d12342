"""The report warns when design runs stood as columns (the response saturates near 90 deg)."""
import pandas as pd

from demcal.report import summary as rs


def _runs(tmp_path, angles):
    p = tmp_path / "runs_detail.csv"
    pd.DataFrame({"run": range(1, len(angles) + 1), "angle_deg": angles}).to_csv(p, index=False)
    return p


def test_columns_are_counted_and_named(tmp_path):
    cols = rs.standing_columns(_runs(tmp_path, [31.0, 86.6, 79.9, 88.7]))
    assert cols == {"n": 2, "of": 4, "runs": [2, 4], "label": "run"}
    text = rs.columns_sentence({"Box-Behnken": cols, "Plackett-Burman": None})
    assert "2 of 4 Box-Behnken runs (runs 2, 4)" in text and "response_surface.ranges" in text


def test_no_warning_without_columns(tmp_path):
    cols = rs.standing_columns(_runs(tmp_path, [25.0, 37.4, 44.0]))
    assert cols["n"] == 0
    assert rs.columns_sentence({"Box-Behnken": cols}) == ""
    assert rs.columns_sentence(None) == ""


def test_verification_columns_are_named_by_seed():
    cols = rs.verification_columns({"seeds": [3001, 3002, 3003], "angles_deg": [36.0, 88.9, 41.0]})
    assert cols == {"n": 1, "of": 3, "runs": [3002], "label": "seed"}
    assert "1 of 3 verification runs (seed 3002)" in rs.columns_sentence({"verification": cols})

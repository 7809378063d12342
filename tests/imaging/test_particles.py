import pandas as pd
import pytest

from demcal.errors import UserError
from demcal.measure.particles import REQUIRED_COLUMNS, load_particles

GOOD = "id,x,y,z,radius,material,clump_id\n0,0.0,0.0,0.002,0.002,RRS,-1\n1,0.004,0,0.002,0.002,RHB,7\n"


def test_load_good(tmp_path):
    p = tmp_path / "particles.csv"
    p.write_text(GOOD)
    df = load_particles(p)
    assert list(df.columns) == list(REQUIRED_COLUMNS)
    assert df["material"].tolist() == ["RRS", "RHB"]
    assert df["clump_id"].tolist() == [-1, 7]
    assert df["x"].dtype == float and df["id"].dtype == "int64"


def test_missing_column_named(tmp_path):
    p = tmp_path / "particles.csv"
    pd.read_csv(pd.io.common.StringIO(GOOD)).drop(columns=["radius"]).to_csv(p, index=False)
    with pytest.raises(UserError, match=r"particles\.csv: missing column\(s\) radius"):
        load_particles(p)


def test_non_numeric_value_named(tmp_path):
    p = tmp_path / "particles.csv"
    p.write_text(GOOD.replace("0.004,0,", "0.004,abc,"))
    with pytest.raises(UserError, match=r"column 'y'.*data row 2"):
        load_particles(p)


def test_bad_radius_and_empty_and_missing(tmp_path):
    p = tmp_path / "particles.csv"
    p.write_text(GOOD.replace("0.002,0.002,RRS", "0.002,-0.002,RRS"))
    with pytest.raises(UserError, match="radius.*> 0"):
        load_particles(p)
    p.write_text(GOOD.splitlines()[0] + "\n")
    with pytest.raises(UserError, match="no particles"):
        load_particles(p)
    with pytest.raises(UserError, match="not found"):
        load_particles(tmp_path / "nope.csv")
    p.write_text("")
    with pytest.raises(UserError, match="not a readable CSV"):
        load_particles(p)

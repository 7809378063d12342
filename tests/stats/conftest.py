"""Shared fixtures: the paper's data and a 'within one unit of the last printed digit' comparison."""
from __future__ import annotations

from decimal import Decimal
from pathlib import Path

import pandas as pd
import pytest
import yaml

PAPER = Path(__file__).resolve().parents[1] / "data" / "paper"
RESPONSE = "repose_angle_deg"
PAPER_DROP = "X4,X4X6,X4X9,X4X10,X4^2,X6^2"


def assert_printed(value: float, printed: str, what: str = "") -> None:
    """``printed`` as in the paper: '0.0894' means |value - 0.0894| <= 0.0001; '<0.0001' means
    value < 0.0001.  The tolerance comes from the digits of the text, never from a fixed epsilon."""
    printed = str(printed).strip()
    if printed.startswith("<"):
        assert value < float(printed[1:]), f"{what}: {value!r} is not {printed}"
        return
    unit = float(Decimal(1).scaleb(Decimal(printed).as_tuple().exponent))
    assert abs(value - float(printed)) <= unit * (1 + 1e-9), \
        f"{what}: computed {value!r}, printed {printed} (allowed +-{unit:g})"


def read_printed(name: str) -> pd.DataFrame:
    """A paper table with every cell kept as text, so the printed digits survive."""
    return pd.read_csv(PAPER / name, dtype=str, keep_default_na=False)


@pytest.fixture(scope="session")
def study() -> dict:
    # BaseLoader keeps scalars as text: 42.50 stays '42.50' (two printed decimals).
    return yaml.load((PAPER / "study.yaml").read_text(), Loader=yaml.BaseLoader)


@pytest.fixture(scope="session")
def bbd():
    from demcal.stats import rsm, tables
    factors = tables.read_factors(PAPER / "table4_bbd_factors.csv", kind="bbd")
    runs = tables.read_runs(PAPER / "table5_bbd_runs.csv", factors)
    names = list(factors["factor"])
    full = rsm.fit_rsm(runs, names, RESPONSE)
    reduced = rsm.drop_terms(runs, full, PAPER_DROP.split(","))
    return {"factors": factors, "runs": runs, "full": full, "reduced": reduced}


@pytest.fixture(scope="session")
def reanalysis(tmp_path_factory):
    """One full `reanalyze` run over the paper's data (with the paper's drop list and target)."""
    from demcal.reanalyze import reanalyze
    out = tmp_path_factory.mktemp("reanalysis")
    result = reanalyze(pb_runs=PAPER / "table2_pb_runs.csv", pb_factors=PAPER / "table1_pb_factors.csv",
                       bbd_runs=PAPER / "table5_bbd_runs.csv", bbd_factors=PAPER / "table4_bbd_factors.csv",
                       drop=PAPER_DROP, target=37.36, out_dir=out)
    return out, result

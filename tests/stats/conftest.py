"""Shared fixtures: the paper's data, fitted once per session."""
from __future__ import annotations

import pytest
import yaml

from paper_digits import PAPER, PAPER_DROP, RESPONSE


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
    from demcal.stats.reanalysis import reanalyze
    out = tmp_path_factory.mktemp("reanalysis")
    result = reanalyze(pb_runs=PAPER / "table2_pb_runs.csv", pb_factors=PAPER / "table1_pb_factors.csv",
                       bbd_runs=PAPER / "table5_bbd_runs.csv", bbd_factors=PAPER / "table4_bbd_factors.csv",
                       drop=PAPER_DROP, target=37.36, out_dir=out)
    return out, result

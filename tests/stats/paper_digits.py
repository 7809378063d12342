"""Helpers for the stats tests: paths to the paper's data and a 'within one unit of the last printed
digit' comparison (a module of its own so no test imports conftest by name)."""
from __future__ import annotations

from decimal import Decimal

import pandas as pd

from demcal.paths import PAPER_DIR

PAPER = PAPER_DIR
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

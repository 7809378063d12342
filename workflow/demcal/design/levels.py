"""Coded <-> actual factor levels: the one place a run's levels are computed and checked.

A level is kept to LEVEL_DIGITS significant digits, the precision a run has always been given
(`--set X9=%.10g`): the design table, the simulation and the check all see the same number, so
the check is exact up to float parsing, with one tolerance.
"""
from __future__ import annotations

import math

import pandas as pd

from demcal.design.factors import factor_table
from demcal.errors import UserError
from demcal.stats import designs

LEVEL_DIGITS = 10
LEVEL_REL_TOL = 1e-9   # the only tolerance: what survives a round trip through text


def run_level(value: float) -> float:
    """A level as a run receives it."""
    return float(f"{float(value):.{LEVEL_DIGITS}g}")


def actual_levels(cfg, design: pd.DataFrame, names, stage: str) -> pd.DataFrame:
    """The design's coded columns turned into run levels (stage ranges applied)."""
    act = designs.coded_to_actual(design[list(names)], factor_table(cfg, names, stage))
    return act.map(run_level)


def check_levels(expected: dict, simulated: dict, where: str) -> None:
    """A run's result must carry the levels its design row (or the optimum) gave it."""
    for name, value in expected.items():
        got = simulated.get(name)
        if got is None:
            raise UserError(f"{where}: the run has no level for {name} (its factor_levels: {sorted(simulated)})")
        if not math.isclose(float(got), float(value), rel_tol=LEVEL_REL_TOL, abs_tol=1e-300):
            raise UserError(f"{where}: simulated {name}={got}, expected {value}: the result is stale "
                            "(rerun it) or was made at another setting")

"""Screening analysis of a two-level (Plackett-Burman) design: effects, ANOVA, significance order.

Numbers only; figures are in ``demcal.stats.plots``.

Definitions (they reproduce Table 3 of the reference study, which was made with Design-Expert):

* ``effect`` is what Design-Expert prints in its coefficient table: the OLS coefficient in coded
  units, i.e. half the difference mean(y | +1) - mean(y | -1).  ``full_effect`` is that difference.
* ``sum_sq`` = N * effect^2 (the columns are orthogonal), 1 df each, so ``mean_square`` = ``sum_sq``.
* The error term comes from the columns no factor uses (the dummies): residual SS of the main-effect
  OLS fit, with N - 1 - k df.  F = MS / MS_residual and p from F(1, df_residual).
* With no residual df left (saturated design), Lenth's (1989) pseudo standard error of the
  effects replaces it: s0 = 1.5 median|c|, PSE = 1.5 median(|c| : |c| < 2.5 s0), t = c / PSE on
  m/3 df (m = number of effects); ``F`` is then t^2 and ``method`` says "lenth".
* ``significance_order`` ranks the factors by p (smallest first; ties broken by |effect|).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy import stats


@dataclass
class ScreeningResult:
    table: pd.DataFrame        # one row per factor
    residual_ss: float
    residual_df: int
    method: str                # "residual" (dummy columns) or "lenth"
    mean: float
    n_runs: int


def lenth_pse(effects: np.ndarray) -> float:
    """Lenth's pseudo standard error of a set of contrasts."""
    c = np.abs(np.asarray(effects, dtype=float))
    s0 = 1.5 * np.median(c)
    trimmed = c[c < 2.5 * s0]
    return float(1.5 * np.median(trimmed)) if trimmed.size else float(s0)


def analyse_screening(runs: pd.DataFrame, factors: list[str], response: str) -> ScreeningResult:
    """Main-effects OLS on coded levels; see the module docstring for every definition."""
    x = runs[factors].astype(float)
    y = runs[response].astype(float).to_numpy()
    n = len(y)
    fit = sm.OLS(y, sm.add_constant(x, has_constant="add")).fit()
    coef = fit.params[factors].to_numpy()
    # Orthogonal +-1 columns: SS of a factor = sum over runs of (coef * x)^2 = N coef^2.
    ss = np.array([float(((coef[j] * x[f]) ** 2).sum()) for j, f in enumerate(factors)])
    df_res = int(n - 1 - len(factors))
    ss_res = float(fit.ssr) if df_res > 0 else 0.0
    if df_res > 0:
        ms_res = ss_res / df_res
        F = ss / ms_res
        p = stats.f.sf(F, 1, df_res)
        method = "residual"
    else:
        pse = lenth_pse(coef)
        t = coef / pse
        F = t ** 2
        p = 2 * stats.t.sf(np.abs(t), len(factors) / 3.0)
        method = "lenth"
    table = pd.DataFrame({
        "factor": factors,
        "effect": coef,
        "full_effect": 2 * coef,
        "sum_sq": ss,
        "df": 1,
        "mean_square": ss,
        "F": F,
        "p": p,
    })
    order = table.assign(_a=-table["effect"].abs()).sort_values(["p", "_a"]).index
    table.loc[order, "significance_order"] = np.arange(1, len(factors) + 1)
    table["significance_order"] = table["significance_order"].astype(int)
    return ScreeningResult(table=table, residual_ss=ss_res, residual_df=max(df_res, 0),
                           method=method, mean=float(y.mean()), n_runs=n)

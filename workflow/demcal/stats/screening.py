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
* A run table with a ``block`` column of two or more seed replicates (``screening.replicates``)
  is analysed in blocks, as Design-Expert does: blocks (sum-to-zero) fitted first, their
  sequential SS reported and not tested, factor SS partial (block-adjusted; with every replicate a
  full PB they equal N effect^2), the residual on N - 1 - k - (B - 1) df split into lack of fit (the
  dummy columns: aliased interactions) and pure error (a point's replicates about their mean,
  after the blocks), with lack of fit tested against pure error.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy import stats

from demcal.errors import UserError
from demcal.stats import rsm


@dataclass
class ScreeningResult:
    table: pd.DataFrame        # one row per factor
    residual_ss: float
    residual_df: int
    method: str                # "residual" (dummy columns) or "lenth"
    mean: float
    n_runs: int
    blocks: dict = field(default_factory=dict)   # blocked analysis: block and pure-error terms, else {}


def lenth_pse(effects: np.ndarray) -> float:
    """Lenth's pseudo standard error of a set of contrasts."""
    c = np.abs(np.asarray(effects, dtype=float))
    s0 = 1.5 * np.median(c)
    trimmed = c[c < 2.5 * s0]
    return float(1.5 * np.median(trimmed)) if trimmed.size else float(s0)


def analyse_screening(runs: pd.DataFrame, factors: list[str], response: str) -> ScreeningResult:
    """Main-effects OLS on coded levels; see the module docstring for every definition."""
    if rsm.block_matrix(runs) is not None:
        return _analyse_blocked(runs, factors, response)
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


def _analyse_blocked(runs: pd.DataFrame, factors: list[str], response: str) -> ScreeningResult:
    """Main effects with the seed replicates as blocks (module docstring, last point)."""
    blocks = rsm.block_matrix(runs)
    y = runs[response].astype(float).to_numpy()
    n, nb, k = len(y), blocks.shape[1], len(factors)
    X = pd.concat([pd.Series(1.0, index=runs.index, name="const"), blocks, runs[factors].astype(float)], axis=1)
    df_res = n - 1 - nb - k
    if np.linalg.matrix_rank(X.to_numpy()) < X.shape[1] or df_res < 1:
        raise UserError(f"{n} screening runs in {nb + 1} blocks cannot estimate {k} main effects with a residual left")
    fit = sm.OLS(y, X).fit()
    rss = float(fit.ssr)
    ms_res = rss / df_res
    Xa = X.to_numpy()
    ss = np.array([rsm._rss(np.delete(Xa, 1 + nb + j, axis=1), y) - rss for j in range(k)])
    F = ss / ms_res
    coef = fit.params[factors].to_numpy()
    table = pd.DataFrame({"factor": factors, "effect": coef, "full_effect": 2 * coef, "sum_sq": ss, "df": 1,
                          "mean_square": ss, "F": F, "p": stats.f.sf(F, 1, df_res)})
    order = table.assign(_a=-table["effect"].abs()).sort_values(["p", "_a"]).index
    table.loc[order, "significance_order"] = np.arange(1, k + 1)
    table["significance_order"] = table["significance_order"].astype(int)
    sst = float(((y - y.mean()) ** 2).sum())
    ss_block = sst - rsm._rss(Xa[:, : 1 + nb], y)
    # pure error: each point's replicates about their mean, after the blocks (saturated model)
    keys = runs[factors].astype(int).astype(str).agg("|".join, axis=1).to_numpy()
    saturated = np.column_stack([pd.get_dummies(keys, dtype=float).to_numpy(), blocks.to_numpy()])
    ss_pe = rsm._rss(saturated, y)
    df_pe = int(n - np.linalg.matrix_rank(saturated))
    ss_lof, df_lof = rss - ss_pe, df_res - df_pe
    lof_F = (ss_lof / df_lof) / (ss_pe / df_pe) if df_lof > 0 and df_pe > 0 and ss_pe > 0 else None
    levels = sorted(runs[rsm.BLOCK].astype(str).unique(), key=lambda v: (len(v), v))
    named = fit.params[list(blocks.columns)]
    effects = {lv: float(named[f"{rsm.BLOCK}[{lv}]"]) for lv in levels[1:]}
    effects[levels[0]] = -float(sum(effects.values()))  # sum-to-zero: the first block is minus the rest
    return ScreeningResult(table=table, residual_ss=rss, residual_df=df_res, method="residual, blocked",
                           mean=float(y.mean()), n_runs=n, blocks={
                               "n_blocks": nb + 1, "block_sum_sq": ss_block, "block_df": nb,
                               "block_effects": {lv: effects[lv] for lv in levels},
                               "lack_of_fit_sum_sq": ss_lof, "lack_of_fit_df": df_lof,
                               "lack_of_fit_F": lof_F,
                               "lack_of_fit_p": float(stats.f.sf(lof_F, df_lof, df_pe)) if lof_F is not None else None,
                               "pure_error_sum_sq": ss_pe, "pure_error_df": df_pe})

r"""Response-surface models: full quadratic OLS in coded units, ANOVA, fit statistics, term reduction.

Numbers only; figures are in ``demcal.stats.plots``.  Definitions chosen because they reproduce the
Design-Expert output printed in the reference study (Tables 6 and 7, Eqs. 2 and 3):

* Term sums of squares are *partial* (Type III): RSS(model without the term) - RSS(model).  For a
  Box-Behnken design the linear and interaction columns are orthogonal, but the squared columns are
  not, so sequential SS would differ; partial SS reproduce X9^2 = 16.58 (full) and 12.18 (reduced).
* model SS = total SS - residual SS; F of every row against the residual mean square.
* Lack of fit against pure error from replicated design points (the centre points of a BBD).
* R2_pred = 1 - PRESS / SS_total with PRESS = sum (e_i / (1 - h_ii))^2.
* CV % = 100 sqrt(MSE) / mean(y); std_dev = sqrt(MSE).
* Adequate precision = (max yhat - min yhat) / sqrt(p MSE / n) over the design points, p = number
  of model parameters including the intercept (p MSE / n is the mean prediction variance).

Term names (one function, :func:`term_name`, makes them all):

* Factor ids are identifiers (``^[A-Za-z][A-Za-z0-9_]*$``): ``X4``, ``fs``, ``mu_s_RRS``.  Refused:
  ``:``, ``*``, ``^`` (the term notation) and a name that reads as X-numbered names run together
  (``X1X2``, which the legacy notation would read as an interaction); see :func:`factor_name_problem`.
* Canonical names: linear ``fs``, interaction ``fs:fr``, square ``fs^2`` (factor order of the
  factor table).
* Legacy: when *every* factor of the model is X-numbered (``X\d+``), the names are those of the
  paper and of Design-Expert's coded tables: ``X4``, ``X4X6`` (concatenated), ``X4^2``.
* User terms (``--drop``, config ``response_surface.drop``; :func:`normalise_term`) may be written
  ``a:b``, ``a*b``, ``a^2``, ``a**2``, ``a*a``, and for X-numbered factors also ``X4X6``, ``X4X4``,
  ``x4^2``; a name matches a factor exactly first, then by a unique case-insensitive match.
"""
from __future__ import annotations

import functools
import itertools
import re
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy import stats

from demcal.errors import UserError

_FACTOR = re.compile(r"X\d+")                       # an X-numbered name (fullmatch: a legacy factor id)
_LEGACY_TERM = re.compile(r"(?:X\d+)+")             # fullmatch: X4, X4X6 (legacy concatenation)
_CONCATENATED = re.compile(r"(?:X\d+){2,}", re.IGNORECASE)
IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
RESERVED = ("Intercept", "block")                   # the constant's coefficient key; the block column
BLOCK = "block"                                     # run-table column of a run's block (its seed replicate)


# ----------------------------------------------------------------------------- terms

def factor_name_problem(name: str) -> str | None:
    """Why ``name`` cannot be a factor id (with the fix), or None when it can."""
    for ch in ":*^":
        if ch in name:
            return (f"factor name '{name}' contains '{ch}', which the term notation uses (a:b or a*b "
                    f"interaction, a^2 square); rename it with letters, digits and '_' only, e.g. "
                    f"'{re.sub(r'[^A-Za-z0-9_]+', '_', name).strip('_') or 'f1'}'")
    if _CONCATENATED.fullmatch(name):
        parts = _FACTOR.findall(name.upper())
        return (f"factor name '{name}' reads as the interaction {' x '.join(parts)} in the legacy "
                f"term notation ({''.join(parts)}); rename it, e.g. '{'_'.join(parts)}'")
    if not IDENTIFIER.fullmatch(name):
        return (f"factor name '{name}' must be an identifier: a letter, then letters, digits or '_' "
                "(e.g. X4, fs, mu_s_RRS)")
    if name in RESERVED:
        return f"factor name '{name}' is reserved (the model's constant, or the block column); rename it"
    return None


def check_factor_names(factors, where: str = "factors") -> None:
    """UserError naming ``where`` if a factor id is refused by :func:`factor_name_problem`."""
    for f in factors:
        problem = factor_name_problem(str(f))
        if problem:
            raise UserError(f"{where}: {problem}")


def legacy_names(factors) -> bool:
    """True when every factor is X-numbered: terms are then named X4, X4X6, X4^2 (the paper's)."""
    return all(_FACTOR.fullmatch(str(f)) for f in factors)


def term_name(factor_tuple, factors) -> str:
    """The canonical name of the product of ``factor_tuple`` (0, 1 or 2 factors, any order).

    () -> 'Intercept'; (a,) -> 'a'; (a, a) -> 'a^2'; (a, b) -> 'a:b', or 'X4X6' when every factor
    of the model is X-numbered.  Factors are put in the order of ``factors``.
    """
    factors = list(factors)
    unknown = [f for f in factor_tuple if f not in factors]
    if unknown:
        raise UserError(f"term of {', '.join(map(str, factor_tuple))}: {', '.join(unknown)} "
                        f"not among the factors ({', '.join(factors)})")
    fs = sorted(factor_tuple, key=factors.index)
    if not fs:
        return "Intercept"
    if len(fs) == 1:
        return fs[0]
    if len(fs) == 2:
        if fs[0] == fs[1]:
            return fs[0] + "^2"
        return fs[0] + fs[1] if legacy_names(factors) else fs[0] + ":" + fs[1]
    raise UserError(f"term {'*'.join(fs)}: only linear, two-factor and squared terms are in the model")


def quadratic_terms(factors: list[str]) -> list[str]:
    """All terms of the full quadratic model, in Design-Expert's order (linear, 2FI, squares)."""
    return ([term_name((f,), factors) for f in factors]
            + [term_name(pair, factors) for pair in itertools.combinations(factors, 2)]
            + [term_name((f, f), factors) for f in factors])


@functools.lru_cache(maxsize=4096)
def term_factors(term: str) -> tuple[str, ...]:
    """Factors of a canonical term name: 'a:b' -> (a, b); 'a^2' -> (a, a); legacy 'X4X6' ->
    ('X4', 'X6'); anything else is one factor (a linear term)."""
    if ":" in term:
        return tuple(term.split(":"))
    if term.endswith("^2"):
        return (term[:-2],) * 2
    if _LEGACY_TERM.fullmatch(term):
        return tuple(_FACTOR.findall(term))
    return (term,)


def _notation(factors: list[str]) -> str:
    a = factors[0] if factors else "a"
    b = factors[1] if len(factors) > 1 else "b"
    legacy = f", {a}{b}" if legacy_names(factors) else ""
    return f"write terms as {a}, {a}:{b} (or {a}*{b}{legacy}) or {a}^2 (or {a}**2, {a}*{a})"


def _resolve(name: str, text: str, factors: list[str]) -> str:
    """Factor id for ``name``: an exact match first, then the unique case-insensitive one."""
    if name in factors:
        return name
    hits = [f for f in factors if f.lower() == name.lower()]
    if len(hits) == 1:
        return hits[0]
    why = (f"'{name}' matches {' and '.join(hits)} when case is ignored, and none exactly" if hits
           else f"'{name}' is not a factor")
    raise UserError(f"term '{text}' is not a model term: {why} (factors are {', '.join(factors)}; "
                    f"{_notation(factors)})")


def normalise_term(text: str, factors: list[str]) -> str:
    """A user's term ('fs:fr', 'fr*fs', 'fs^2', 'fs**2', 'fs*fs'; for X-numbered factors also
    'X4X6', 'X4X4', 'x4^2') -> its canonical name (see :func:`term_name`)."""
    factors = list(factors)
    t = str(text).strip().replace(" ", "").replace("**", "^")

    def refuse(why: str):
        raise UserError(f"term '{text}' is not a model term: {why} (factors are {', '.join(factors)}; "
                        f"{_notation(factors)})")

    if not t:
        refuse("it is empty")
    if "^" in t:
        base, _, power = t.partition("^")
        if power != "2" or not base or any(c in base for c in ":*"):
            refuse("the only power in the model is a single factor squared, a^2")
        names = [base, base]
    else:
        names = re.split(r"[:*]", t)
        if any(not n for n in names):
            refuse("a factor name is missing around ':' or '*'")
    if len(names) == 1 and names[0] not in factors and _CONCATENATED.fullmatch(names[0]) \
            and not any(f.lower() == names[0].lower() for f in factors):
        names = _FACTOR.findall(names[0].upper())   # legacy X4X6 / X4X4 / x4x6
    if len(names) > 2:
        refuse("only linear, two-factor and squared terms are in the model")
    return term_name(tuple(_resolve(n, str(text), factors) for n in names), factors)


def model_matrix(coded: pd.DataFrame, terms: list[str]) -> pd.DataFrame:
    cols = {"Intercept": np.ones(len(coded))}
    for t in terms:
        v = np.ones(len(coded))
        for f in term_factors(t):
            v = v * coded[f].to_numpy(dtype=float)
        cols[t] = v
    return pd.DataFrame(cols, index=coded.index)


# ----------------------------------------------------------------------------- fit

@dataclass
class RSMFit:
    factors: list[str]
    terms: list[str]
    response: str
    coefficients: pd.Series          # coded units, 'Intercept' first
    anova: pd.DataFrame
    stats: dict
    fitted: np.ndarray
    residuals: np.ndarray
    results: object = field(repr=False)   # statsmodels RegressionResults

    def predict(self, coded: pd.DataFrame) -> np.ndarray:
        """Prediction at coded points (a DataFrame with the factor columns)."""
        return model_matrix(coded, self.terms).to_numpy() @ self.coefficients.to_numpy()

    def predict_array(self, coded: np.ndarray) -> np.ndarray:
        """Fast prediction for an (n, len(factors)) array in factor order (optimiser inner loop)."""
        x = np.atleast_2d(np.asarray(coded, dtype=float))
        y = np.full(len(x), float(self.coefficients["Intercept"]))
        for t in self.terms:
            y = y + float(self.coefficients[t]) * np.prod(
                x[:, [self.factors.index(f) for f in term_factors(t)]], axis=1)
        return y


def _rss(X: np.ndarray, y: np.ndarray) -> float:
    beta, *_ = np.linalg.lstsq(X, y, rcond=None)
    r = y - X @ beta
    return float(r @ r)


def fit_rsm(runs: pd.DataFrame, factors: list[str], response: str,
            terms: list[str] | None = None) -> RSMFit:
    """OLS of ``response`` on ``terms`` (default: full quadratic) in coded units, with ANOVA."""
    check_factor_names(factors, "model factors")
    # canonical names whatever notation the caller used (a no-op for names made here)
    terms = (quadratic_terms(factors) if terms is None
             else [term_name(term_factors(t), factors) for t in terms])
    X = model_matrix(runs[factors], terms)
    y = runs[response].to_numpy(dtype=float)
    blocks = block_matrix(runs)
    if blocks is not None:
        return _fit_blocked(runs, factors, response, terms, X, y, blocks)
    n, p = X.shape
    res, rss, df_res, mse, sst = _ols(X, y, terms)
    Xa = X.to_numpy()

    rows = [("model", sst - rss, p - 1)]
    for j, t in enumerate(terms, start=1):
        rows.append((t, _rss(np.delete(Xa, j, axis=1), y) - rss, 1))
    anova = pd.DataFrame(rows, columns=["source", "sum_sq", "df"])
    anova["mean_square"] = anova["sum_sq"] / anova["df"]
    anova["F"] = anova["mean_square"] / mse
    anova["p"] = stats.f.sf(anova["F"], anova["df"], df_res)

    # Pure error: scatter of replicated design points about their own mean.
    keys = runs[factors].round(9).astype(str).agg("|".join, axis=1)
    groups = pd.Series(y).groupby(keys.to_numpy())
    ss_pe = float(groups.apply(lambda g: ((g - g.mean()) ** 2).sum()).sum())
    df_pe = int((groups.size() - 1).sum())
    anova, lof_p = _error_rows(anova, rss, df_res, ss_pe, df_pe, sst, n - 1)

    h = res.get_influence().hat_matrix_diag
    press = float(((res.resid / (1 - h)) ** 2).sum())
    fitted = np.asarray(res.fittedvalues)
    summary = {
        "R2": 1 - rss / sst,
        "R2_adj": 1 - mse / (sst / (n - 1)),
        "R2_pred": 1 - press / sst,
        "PRESS": press,
        "std_dev": float(np.sqrt(mse)),
        "mean": float(y.mean()),
        "CV_percent": float(100 * np.sqrt(mse) / y.mean()),
        "adequate_precision": float((fitted.max() - fitted.min()) / np.sqrt(p * mse / n)),
        "lack_of_fit_p": lof_p,
        "model_F": float(anova.loc[0, "F"]),
        "model_p": float(anova.loc[0, "p"]),
        "n_runs": n,
        "n_parameters": p,
    }
    return RSMFit(factors=list(factors), terms=terms, response=response,
                  coefficients=pd.Series(res.params, index=X.columns), anova=anova, stats=summary,
                  fitted=fitted, residuals=np.asarray(res.resid), results=res)


def _ols(X: pd.DataFrame, y: np.ndarray, terms: list[str], with_blocks: str = ""):
    """(statsmodels result, residual SS, residual df, MSE, total SS) of y on X, refused when the
    design cannot estimate the terms or leaves no residual."""
    n, p = X.shape
    if np.linalg.matrix_rank(X.to_numpy()) < p:
        raise UserError(f"the design cannot estimate all terms of the model ({', '.join(terms)}){with_blocks}: "
                        "the model matrix is rank deficient")
    if n <= p:
        raise UserError(f"{n} runs cannot fit {p} parameters{with_blocks} with any residual left")
    res = sm.OLS(y, X).fit()
    rss, df_res = float(res.ssr), int(n - p)
    return res, rss, df_res, rss / df_res, float(((y - y.mean()) ** 2).sum())


def _error_rows(anova, rss, df_res, ss_pe, df_pe, ss_total, df_total):
    """Residual, lack of fit against pure error (when both have df), and total rows."""
    mse = rss / df_res
    df_lof = df_res - df_pe
    tail = [{"source": "residual", "sum_sq": rss, "df": df_res, "mean_square": mse}]
    lof_p = float("nan")
    if df_pe > 0 and df_lof > 0:
        ms_lof, ms_pe = (rss - ss_pe) / df_lof, ss_pe / df_pe
        f_lof = ms_lof / ms_pe if ms_pe > 0 else float("inf")
        lof_p = float(stats.f.sf(f_lof, df_lof, df_pe))
        tail += [{"source": "lack_of_fit", "sum_sq": rss - ss_pe, "df": df_lof, "mean_square": ms_lof,
                  "F": f_lof, "p": lof_p},
                 {"source": "pure_error", "sum_sq": ss_pe, "df": df_pe, "mean_square": ms_pe}]
    tail.append({"source": "total", "sum_sq": ss_total, "df": df_total})
    return pd.concat([anova, pd.DataFrame(tail)], ignore_index=True), lof_p


# ----------------------------------------------------------------------------- blocks

def block_matrix(runs: pd.DataFrame) -> pd.DataFrame | None:
    """Sum-to-zero columns of the run table's `block` column (None: no column, or one block).

    A block is a seed replicate: every design point of replicate r ran with the same packing seed,
    so a block effect is a packing effect shared by the whole replicate. Sum-to-zero coding keeps
    the intercept the mean over blocks, so the model predicts at the average packing."""
    if BLOCK not in runs or runs[BLOCK].nunique() < 2:
        return None
    levels = sorted(runs[BLOCK].astype(str).unique(), key=lambda v: (len(v), v))
    b = runs[BLOCK].astype(str).to_numpy()
    cols = {f"{BLOCK}[{lv}]": np.where(b == lv, 1.0, np.where(b == levels[0], -1.0, 0.0)) for lv in levels[1:]}
    return pd.DataFrame(cols, index=runs.index)


def _fit_blocked(runs, factors, response, terms, X, y, blocks) -> "RSMFit":
    """The quadratic with blocks fitted first (Design-Expert's blocked ANOVA): a block row (sum of
    squares of the blocks, sequential, not tested), the model and its terms (partial, block-
    adjusted), residual, lack of fit and pure error (replicates of a point, block-adjusted)."""
    Xb = pd.concat([X[["Intercept"]], blocks, X[terms]], axis=1)
    n, p_all = Xb.shape
    nb, p = blocks.shape[1], len(terms)
    res, rss, df_res, mse, sst = _ols(Xb, y, terms, f" (with {nb + 1} blocks)")
    ss_block = sst - _rss(Xb.iloc[:, : 1 + nb].to_numpy(), y)
    Xa = Xb.to_numpy()
    rows = [("block", ss_block, nb), ("model", sst - ss_block - rss, p)]
    for j, t in enumerate(terms, start=1 + nb):
        rows.append((t, _rss(np.delete(Xa, j, axis=1), y) - rss, 1))
    anova = pd.DataFrame(rows, columns=["source", "sum_sq", "df"])
    anova["mean_square"] = anova["sum_sq"] / anova["df"]
    anova["F"] = anova["mean_square"] / mse
    anova["p"] = stats.f.sf(anova["F"], anova["df"], df_res)
    anova.loc[0, ["F", "p"]] = np.nan  # blocks are a restriction on randomisation: not tested
    # pure error: a point's replicates about their own mean, after the blocks (saturated model)
    keys = runs[factors].round(9).astype(str).agg("|".join, axis=1).to_numpy()
    points = pd.get_dummies(keys, dtype=float).to_numpy()
    saturated = np.column_stack([points, blocks.to_numpy()])
    ss_pe = _rss(saturated, y)
    df_pe = int(n - np.linalg.matrix_rank(saturated))
    anova, lof_p = _error_rows(anova, rss, df_res, ss_pe, df_pe, sst, n - 1)
    coef = pd.Series(res.params, index=Xb.columns)
    model_fitted = X[["Intercept"] + terms].to_numpy() @ coef[["Intercept"] + terms].to_numpy()
    h = res.get_influence().hat_matrix_diag
    press = float(((res.resid / (1 - h)) ** 2).sum())
    ss_adj = sst - ss_block  # R2 of the model on the block-adjusted total, as Design-Expert
    summary = {
        "R2": 1 - rss / ss_adj,
        "R2_adj": 1 - mse / (ss_adj / (n - 1 - nb)),
        "R2_pred": 1 - press / ss_adj,
        "PRESS": press,
        "std_dev": float(np.sqrt(mse)),
        "mean": float(y.mean()),
        "CV_percent": float(100 * np.sqrt(mse) / y.mean()),
        "adequate_precision": float((model_fitted.max() - model_fitted.min()) / np.sqrt((p + 1) * mse / n)),
        "lack_of_fit_p": lof_p,
        "model_F": float(anova.loc[1, "F"]),
        "model_p": float(anova.loc[1, "p"]),
        "n_runs": n,
        "n_parameters": p + 1,
        "n_blocks": nb + 1,
        "block_effects": {k: float(v) for k, v in coef[blocks.columns].items()},
    }
    return RSMFit(factors=list(factors), terms=terms, response=response,
                  coefficients=coef[["Intercept"] + terms], anova=anova, stats=summary,
                  fitted=np.asarray(res.fittedvalues), residuals=np.asarray(res.resid), results=res)


# ----------------------------------------------------------------------------- reduction

def drop_terms(runs: pd.DataFrame, full: RSMFit, drop: list[str]) -> RSMFit:
    """Refit without the listed terms (names normalised; unknown or absent terms are refused)."""
    names = [normalise_term(t, full.factors) for t in drop]
    absent = [t for t in names if t not in full.terms]
    if absent:
        raise UserError(f"cannot drop {', '.join(absent)}: not in the model ({', '.join(full.terms)})")
    keep = [t for t in full.terms if t not in names]
    if not keep:
        raise UserError("dropping every term leaves no model")
    return fit_rsm(runs, full.factors, full.response, keep)


def _blocked(term: str, terms: list[str]) -> bool:
    """Hierarchy: a term stays while a higher-order term containing its factors stays."""
    fs = set(term_factors(term))
    return any(o != term and len(term_factors(o)) > len(term_factors(term)) and fs <= set(term_factors(o))
               for o in terms)


def backward_eliminate(runs: pd.DataFrame, full: RSMFit, alpha: float = 0.1,
                       hierarchy: bool = True) -> tuple[RSMFit, list[str]]:
    """Remove, one at a time, the term with the largest p above ``alpha`` (Design-Expert's
    'alpha out', default 0.1).  Returns the final fit and the removed terms in removal order."""
    fit, removed = full, []
    while len(fit.terms) > 1:
        a = fit.anova.set_index("source").loc[fit.terms, "p"]
        eligible = [t for t in fit.terms if a[t] > alpha and not (hierarchy and _blocked(t, fit.terms))]
        if not eligible:
            break
        worst = max(eligible, key=lambda t: a[t])
        removed.append(worst)
        fit = fit_rsm(runs, fit.factors, fit.response, [t for t in fit.terms if t != worst])
    return fit, removed


# ----------------------------------------------------------------------------- equations

def actual_equation(fit: RSMFit, factors: pd.DataFrame) -> dict[str, float]:
    """Coefficients of the same polynomial in actual units (coded x = (a - centre) / half-range).

    Keys are the model's term names ('Intercept', 'X4', 'X4X6', 'X4^2'; 'fs:fr' with free names),
    now multiplying actual values.
    """
    f = factors.set_index("factor")
    centre = ((f["low"] + f["high"]) / 2).to_dict()
    half = ((f["high"] - f["low"]) / 2).to_dict()
    poly: dict[tuple, float] = {}
    for name, b in fit.coefficients.items():
        # product over the term's factors of (a/h - c/h), expanded monomial by monomial
        terms = [{(): float(b)}]
        for x in ([] if name == "Intercept" else term_factors(name)):
            nxt = {}
            for mono, c in terms[0].items():
                up = tuple(sorted(mono + (x,), key=fit.factors.index))
                nxt[up] = nxt.get(up, 0.0) + c / half[x]
                nxt[mono] = nxt.get(mono, 0.0) - c * centre[x] / half[x]
            terms = [nxt]
        for mono, c in terms[0].items():
            poly[mono] = poly.get(mono, 0.0) + c
    out = {}
    for mono in [()] + [tuple(term_factors(t)) for t in fit.terms]:
        out[term_name(mono, fit.factors)] = poly.get(mono, 0.0)
    return out


def equation_text(coefficients: dict[str, float], response: str, digits: int = 4) -> str:
    """'y = 41.57 + 1.98*X6 - 2.16*X6*X9 + 3.1*X9^2 ...' (``digits`` significant digits); products
    are shown a*b and squares a^2 whatever the term notation ('fs:fr' -> fs*fr)."""
    parts = [f"{coefficients['Intercept']:.{digits}g}"]
    for k, v in coefficients.items():
        if k == "Intercept":
            continue
        fs = term_factors(k)
        shown = fs[0] + "^2" if len(fs) == 2 and fs[0] == fs[1] else "*".join(fs)
        parts.append(f"{'-' if v < 0 else '+'} {abs(v):.{digits}g}*{shown}")
    return f"{response} = " + " ".join(parts)


# ----------------------------------------------------------------------------- diagnostics

def diagnostics(fit: RSMFit, runs: pd.DataFrame) -> pd.DataFrame:
    """Per run: actual, predicted, residual, leverage, studentized residuals, Cook's distance."""
    infl = fit.results.get_influence()
    return pd.DataFrame({
        # run labels may be text (e.g. "A3"); plots need a number, so fall back to the row position
        "run": (pd.to_numeric(runs["run"], errors="coerce").fillna(pd.Series(np.arange(1, len(runs) + 1),
                                                                            index=runs.index)).to_numpy()
                if "run" in runs else np.arange(1, len(runs) + 1)),
        "actual": runs[fit.response].to_numpy(dtype=float),
        "predicted": fit.fitted,
        "residual": fit.residuals,
        "leverage": infl.hat_matrix_diag,
        "studentized_internal": infl.resid_studentized_internal,
        "studentized_external": infl.resid_studentized_external,
        "cooks_distance": infl.cooks_distance[0],
    })


def box_cox(fit: RSMFit, runs: pd.DataFrame, lambdas: np.ndarray | None = None) -> dict:
    """Box-Cox check as Design-Expert plots it: ln(residual SS) of the geometric-mean-scaled
    transform against lambda, best lambda and its 95 % interval (chi-square, 1 df)."""
    y = runs[fit.response].to_numpy(dtype=float)
    if np.any(y <= 0):
        return {"applicable": False, "reason": "response has values <= 0"}
    lambdas = np.linspace(-3, 3, 121) if lambdas is None else np.asarray(lambdas)
    X = model_matrix(runs[fit.factors], fit.terms).to_numpy()
    gm = float(np.exp(np.log(y).mean()))
    ln_ss = []
    for lam in lambdas:
        z = gm * np.log(y) if abs(lam) < 1e-12 else (y ** lam - 1) / (lam * gm ** (lam - 1))
        ln_ss.append(np.log(_rss(X, z)))
    ln_ss = np.array(ln_ss)
    best = int(np.argmin(ln_ss))
    df_res = len(y) - X.shape[1]
    # SS_lambda* (1 + t^2/df) cut-off, as in Box, Hunter & Hunter
    cut = ln_ss[best] + np.log(1 + stats.t.ppf(0.975, df_res) ** 2 / df_res)
    inside = lambdas[ln_ss <= cut]
    return {"applicable": True, "lambda": lambdas.tolist(), "ln_residual_ss": ln_ss.tolist(),
            "best_lambda": float(lambdas[best]), "ci_low": float(inside.min()),
            "ci_high": float(inside.max()), "cutoff": float(cut),
            "includes_1": bool(inside.min() <= 1 <= inside.max())}

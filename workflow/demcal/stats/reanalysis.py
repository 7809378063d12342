"""The analysis of Plackett-Burman and/or Box-Behnken run tables (EDEM, lab, a paper, or this
workflow's own runs), without simulating anything: what `demcal reanalyze` and the workflow's
analysis rules call.

:func:`reanalyze` writes to ``out_dir``:

* ``pb_significance.csv`` (factor, effect, mean_square, F, p, significance_order), ``pb_summary.json``,
  ``pb_pareto.png``, ``pb_half_normal.png``
* ``bbd_anova_full.csv``, ``bbd_anova_reduced.csv`` (source, sum_sq, df, mean_square, F, p),
  ``bbd_models.json``, ``bbd_diagnostics.csv``, diagnostic and response-surface PNGs
* with a target: ``optimum_solutions.csv``, ``optimum_note.txt``, ``optimum_solutions.png``
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd

from demcal.errors import UserError
from demcal.stats import desirability, designs, rsm, screening, tables

ANOVA_COLUMNS = ["source", "sum_sq", "df", "mean_square", "F", "p"]
PB_COLUMNS = ["factor", "effect", "mean_square", "F", "p", "significance_order"]


def _clean(v):
    """JSON has no NaN: write null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    return v


def _model_json(fit: rsm.RSMFit, factors: pd.DataFrame, how: str, removed: list[str]) -> dict:
    coded = {k: float(v) for k, v in fit.coefficients.items()}
    actual = rsm.actual_equation(fit, factors)
    s = fit.stats
    return _clean({
        "terms": fit.terms,
        "reduction": how,
        "removed_terms": removed,
        "coefficients": coded,
        "equation_coded": rsm.equation_text(coded, fit.response),
        "coefficients_actual": actual,
        "equation_actual": rsm.equation_text(actual, fit.response, digits=6),
        **{k: float(s[k]) for k in ("R2", "R2_adj", "R2_pred", "PRESS", "CV_percent", "adequate_precision",
                                    "lack_of_fit_p", "std_dev", "mean", "model_F", "model_p")},
        "n_runs": int(s["n_runs"]),
        "n_parameters": int(s["n_parameters"]),
        # a replicated design: its seed blocks (sum-to-zero effects) and pure error from the replicates
        **({"n_blocks": int(s["n_blocks"]), "block_effects": s["block_effects"],
            "pure_error_df": _row(fit.anova, "pure_error", "df"),
            "pure_error_sum_sq": _row(fit.anova, "pure_error", "sum_sq"),
            "block_sum_sq": _row(fit.anova, "block", "sum_sq")} if "n_blocks" in s else {}),
    })


def _row(anova, source, column):
    sel = anova.loc[anova["source"] == source, column]
    return float(sel.iloc[0]) if len(sel) else None


def _parse_drop(drop) -> list[str] | None:
    if drop is None:
        return None
    items = drop.split(",") if isinstance(drop, str) else list(drop)
    items = [t.strip() for t in items if t.strip()]
    if not items:
        raise UserError("--drop is empty: give terms like X4,X4X6,X4^2 or fs,fs:fr,fs^2")
    return items


def reanalyze(pb_runs=None, pb_factors=None, bbd_runs=None, bbd_factors=None, drop=None, target=None,
              out_dir="results/reanalysis", response: str = tables.DEFAULT_RESPONSE, alpha: float = 0.1,
              hierarchy: bool = True, target_half_width: float | None = None, n_starts: int = 64,
              seed: int = 0, min_desirability: float = 0.999, plots: bool = True) -> dict:
    """Run every part whose inputs are given; return {'files': [...], and the result objects}.

    ``drop``: list or comma-separated string of terms; without it the reduced model is backward
    elimination at ``alpha`` (hierarchical unless ``hierarchy=False``).  ``target`` needs the BBD part.
    The exported solutions are the distinct optima with desirability >= ``min_desirability``.
    """
    if (pb_runs is None) != (pb_factors is None):
        raise UserError("the PB part needs both --pb-runs and --pb-factors")
    if (bbd_runs is None) != (bbd_factors is None):
        raise UserError("the BBD part needs both --bbd-runs and --bbd-factors")
    if pb_runs is None and bbd_runs is None:
        raise UserError("nothing to do: give --pb-runs/--pb-factors and/or --bbd-runs/--bbd-factors")
    if target is not None and bbd_runs is None:
        raise UserError("--target needs a response surface: give --bbd-runs and --bbd-factors")
    drop = _parse_drop(drop)
    if drop is not None and bbd_runs is None:
        raise UserError("--drop needs --bbd-runs and --bbd-factors")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    result: dict = {"files": files}
    # Lazy import: plots pull in matplotlib, which --no-plots and number-only callers skip.
    plots_mod = None
    if plots:
        from demcal.stats import plots as plots_mod

    if pb_runs is not None:
        pf = tables.read_factors(pb_factors, kind="pb")
        pr = tables.read_runs(pb_runs, pf, response=response)
        names = list(pf["factor"])
        designs.validate_design(pr, "pb", names, source=str(pb_runs))
        if len(pr) - 1 - len(names) < 0:
            raise UserError(f"{pb_runs}: {len(pr)} runs cannot estimate {len(names)} main effects")
        sc = screening.analyse_screening(pr, names, response)
        result["screening"] = sc
        files.append(out / "pb_significance.csv")
        sc.table[PB_COLUMNS].to_csv(files[-1], index=False)
        files.append(out / "pb_summary.json")
        files[-1].write_text(json.dumps(_clean({
            "error_estimate": sc.method, "residual_df": sc.residual_df, "residual_ss": sc.residual_ss,
            "mean": sc.mean, "n_runs": sc.n_runs, "response": response,
            "effect_definition": "coded OLS coefficient = half of mean(high) - mean(low), as Design-Expert",
            "full_effects": dict(zip(sc.table["factor"], sc.table["full_effect"].astype(float))),
            "sum_sq": dict(zip(sc.table["factor"], sc.table["sum_sq"].astype(float))),
            **sc.blocks}), indent=2))  # a replicated screen: its seed blocks, lack of fit and pure error
        if plots_mod:
            files.append(plots_mod.pareto_chart(sc, out / "pb_pareto.png"))
            files.append(plots_mod.half_normal_plot(sc, out / "pb_half_normal.png"))

    if bbd_runs is not None:
        bf = tables.read_factors(bbd_factors, kind="bbd")
        br = tables.read_runs(bbd_runs, bf, response=response)
        names = list(bf["factor"])
        designs.validate_design(br, "bbd", names, source=str(bbd_runs))
        full = rsm.fit_rsm(br, names, response)
        if drop is not None:
            reduced = rsm.drop_terms(br, full, drop)
            removed = [rsm.normalise_term(t, names) for t in drop]
            how = "explicit drop list"
        else:
            reduced, removed = rsm.backward_eliminate(br, full, alpha=alpha, hierarchy=hierarchy)
            how = f"backward elimination, alpha out {alpha:g}, {'hierarchical' if hierarchy else 'no hierarchy'}"
        result.update(full=full, reduced=reduced, bbd_runs=br, bbd_factors=bf)
        for label, fit in (("full", full), ("reduced", reduced)):
            files.append(out / f"bbd_anova_{label}.csv")
            fit.anova[ANOVA_COLUMNS].to_csv(files[-1], index=False)
        models = {"response": response,
                  "full": _model_json(full, bf, "none (full quadratic)", []),
                  "reduced": _model_json(reduced, bf, how, removed),
                  "box_cox_reduced": _clean({k: v for k, v in rsm.box_cox(reduced, br).items()
                                             if k not in ("lambda", "ln_residual_ss")})}
        files.append(out / "bbd_models.json")
        files[-1].write_text(json.dumps(models, indent=2))
        files.append(out / "bbd_diagnostics.csv")
        rsm.diagnostics(reduced, br).to_csv(files[-1], index=False)
        if plots_mod:
            for label, fit in (("full", full), ("reduced", reduced)):
                files.extend(plots_mod.diagnostic_plots(fit, br, out, prefix=f"bbd_{label}"))
            files.extend(plots_mod.response_surfaces(reduced, bf, out, prefix="bbd_reduced"))

        if target is not None:
            fits = {response: reduced}
            goals = [desirability.target_goal(reduced, float(target), half_width=target_half_width)]
            sol = desirability.optimise(fits, bf, goals, n_starts=n_starts, seed=seed,
                                        min_desirability=min_desirability)
            note = desirability.underdetermination_note(fits, bf, goals, len(sol))
            if sol.empty:
                note = (f"no setting in the design box reaches desirability {min_desirability:g} for "
                        f"target {target:g}.\n" + note)
            result.update(solutions=sol, goals=goals, note=note)
            files.append(out / "optimum_solutions.csv")
            sol.to_csv(files[-1], index=False)
            files.append(out / "optimum_note.txt")
            files[-1].write_text(note + "\n")
            if plots_mod and not sol.empty:
                files.append(plots_mod.solutions_plot(sol, bf, out / "optimum_solutions.png"))
    return result

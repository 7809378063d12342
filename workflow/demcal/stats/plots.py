"""Figures (PNG, matplotlib Agg) from the result objects of screening / rsm / desirability.

Each function writes its file(s) and returns the path(s); none of them computes statistics of its
own beyond what a plot needs (quantiles, grids), so the numbers stay in the number modules.
"""
from __future__ import annotations

import itertools
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display on cluster nodes / CI
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from demcal.stats import rsm  # noqa: E402


def _save(fig, path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def _label(factors: pd.DataFrame | None, name: str) -> str:
    if factors is None:
        return name
    row = factors.set_index("factor").loc[name]
    unit = f" [{row['unit']}]" if isinstance(row["unit"], str) and row["unit"] else ""
    return f"{name} {row['parameter']} {row['pair']}{unit}"


# ----------------------------------------------------------------------------- screening

def pareto_chart(result, path, alpha: float = 0.05) -> Path:
    """|t| of every effect, largest first, with the t limit and the Bonferroni limit."""
    t = result.table.assign(t=np.sqrt(result.table["F"]) * np.sign(result.table["effect"]))
    t = t.reindex(t["t"].abs().sort_values(ascending=False).index)
    df = result.residual_df if result.method.startswith("residual") else len(t) / 3.0
    t_lim = stats.t.ppf(1 - alpha / 2, df)
    bonf = stats.t.ppf(1 - alpha / (2 * len(t)), df)
    fig, ax = plt.subplots(figsize=(7, 4))
    colours = ["tab:orange" if v > 0 else "tab:blue" for v in t["t"]]
    ax.bar(t["factor"], t["t"].abs(), color=colours)
    ax.axhline(t_lim, color="k", ls="--", lw=1, label=f"t limit ({t_lim:.2f})")
    ax.axhline(bonf, color="r", ls=":", lw=1, label=f"Bonferroni limit ({bonf:.2f})")
    ax.set_ylabel("|t| of effect")
    ax.set_title(f"Pareto chart (orange: positive, blue: negative; error from {result.method})")
    ax.legend()
    return _save(fig, path)


def half_normal_plot(result, path) -> Path:
    """|full effect| against half-normal quantiles; effects off the line through the small ones
    are the active factors."""
    e = result.table[["factor", "full_effect"]].assign(a=lambda d: d["full_effect"].abs()).sort_values("a")
    m = len(e)
    q = stats.halfnorm.ppf((np.arange(1, m + 1) - 0.5) / m)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    ax.scatter(e["a"], q, color=["tab:orange" if v > 0 else "tab:blue" for v in e["full_effect"]])
    for (_, row), qq in zip(e.iterrows(), q):
        ax.annotate(row["factor"], (row["a"], qq), textcoords="offset points", xytext=(4, -3), fontsize=8)
    # reference line through the origin, fitted to the smaller half of the effects (the likely noise)
    small, qs = e["a"].to_numpy()[: max(2, m // 2)], q[: max(2, m // 2)]
    slope = float(qs @ small / max(small @ small, 1e-12))
    ax.plot([0, e["a"].max()], [0, slope * e["a"].max()], "k--", lw=1)
    ax.set_xlabel("|effect| (high - low)")
    ax.set_ylabel("half-normal quantile")
    ax.set_title("Half-normal plot of effects")
    return _save(fig, path)


# ----------------------------------------------------------------------------- RSM diagnostics

def diagnostic_plots(fit, runs: pd.DataFrame, out_dir, prefix: str = "bbd_reduced") -> list[Path]:
    """Normal probability of residuals, residuals vs predicted / vs run, predicted vs actual,
    Cook's distance, leverage and Box-Cox, one PNG each."""
    out_dir = Path(out_dir)
    d = rsm.diagnostics(fit, runs)
    r = d["studentized_external"].to_numpy()
    paths = []

    fig, ax = plt.subplots(figsize=(5, 4.5))
    (osm, osr), (slope, icpt, _) = stats.probplot(r, dist="norm")
    ax.scatter(osr, osm)
    ax.plot(slope * osm + icpt, osm, "k--", lw=1)
    ax.set_xlabel("externally studentized residual")
    ax.set_ylabel("normal quantile")
    ax.set_title("Normal plot of residuals")
    paths.append(_save(fig, out_dir / f"{prefix}_normal_residuals.png"))

    lim = 3.0
    for x, xl, name in [(d["predicted"], "predicted", "residuals_vs_predicted"),
                        (d["run"].astype(float), "run number", "residuals_vs_run")]:
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.scatter(x, r)
        if name.endswith("run"):
            ax.plot(x, r, lw=0.5, color="grey")
        for v in (-lim, 0, lim):
            ax.axhline(v, color="r" if v else "k", ls="--" if v else "-", lw=1)
        ax.set_xlabel(xl)
        ax.set_ylabel("externally studentized residual")
        ax.set_title(f"Residuals vs {xl}")
        paths.append(_save(fig, out_dir / f"{prefix}_{name}.png"))

    fig, ax = plt.subplots(figsize=(5, 4.5))
    ax.scatter(d["actual"], d["predicted"])
    lo, hi = d[["actual", "predicted"]].min().min(), d[["actual", "predicted"]].max().max()
    ax.plot([lo, hi], [lo, hi], "k--", lw=1)
    ax.set_xlabel(f"actual {fit.response}")
    ax.set_ylabel(f"predicted {fit.response}")
    ax.set_title("Predicted vs actual")
    paths.append(_save(fig, out_dir / f"{prefix}_predicted_vs_actual.png"))

    n, p = len(d), fit.stats["n_parameters"]
    for col, ref, name in [("cooks_distance", stats.f.ppf(0.5, p, n - p), "cooks_distance"),
                           ("leverage", 2 * p / n, "leverage")]:
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.vlines(d["run"].astype(float), 0, d[col])
        ax.scatter(d["run"].astype(float), d[col], s=12)
        ax.axhline(ref, color="r", ls="--", lw=1, label=f"reference {ref:.2f}")
        ax.set_xlabel("run number")
        ax.set_ylabel(col.replace("_", " "))
        ax.legend()
        ax.set_title(col.replace("_", " ").capitalize())
        paths.append(_save(fig, out_dir / f"{prefix}_{name}.png"))

    bc = rsm.box_cox(fit, runs)
    if bc["applicable"]:
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.plot(bc["lambda"], bc["ln_residual_ss"])
        ax.axhline(bc["cutoff"], color="r", ls="--", lw=1, label="95 % limit")
        ax.axvline(bc["best_lambda"], color="g", lw=1, label=f"best lambda {bc['best_lambda']:.2f}")
        ax.axvline(1.0, color="b", ls=":", lw=1, label="current (lambda = 1)")
        ax.set_xlabel("lambda")
        ax.set_ylabel("ln(residual SS)")
        ax.set_title("Box-Cox plot")
        ax.legend(fontsize=8)
        paths.append(_save(fig, out_dir / f"{prefix}_box_cox.png"))
    return paths


# ----------------------------------------------------------------------------- surfaces

def response_surfaces(fit, factors: pd.DataFrame, out_dir, prefix: str = "bbd_reduced",
                      pairs: list[tuple[str, str]] | None = None, n_grid: int = 41) -> list[Path]:
    """3D surface and contour plot for each factor pair (others at their centre), actual units.
    Default pairs: every pair of factors that appear in the model (the paper's Fig. 3)."""
    f = factors.set_index("factor")
    used = [x for x in fit.factors if any(x in rsm.term_factors(t) for t in fit.terms)]
    pairs = list(itertools.combinations(used, 2)) if pairs is None else pairs
    out_dir = Path(out_dir)
    paths = []
    g = np.linspace(-1, 1, n_grid)
    for a, b in pairs:
        A, B = np.meshgrid(g, g)
        coded = np.zeros((A.size, len(fit.factors)))
        coded[:, fit.factors.index(a)] = A.ravel()
        coded[:, fit.factors.index(b)] = B.ravel()
        Z = fit.predict_array(coded).reshape(A.shape)
        Aa = (f.loc[a, "low"] + f.loc[a, "high"]) / 2 + A * (f.loc[a, "high"] - f.loc[a, "low"]) / 2
        Bb = (f.loc[b, "low"] + f.loc[b, "high"]) / 2 + B * (f.loc[b, "high"] - f.loc[b, "low"]) / 2
        fig = plt.figure(figsize=(11, 4.5))
        ax = fig.add_subplot(1, 2, 1, projection="3d")
        ax.plot_surface(Aa, Bb, Z, cmap="viridis", linewidth=0, antialiased=True)
        ax.set_xlabel(a)
        ax.set_ylabel(b)
        ax.set_zlabel(fit.response)
        ax2 = fig.add_subplot(1, 2, 2)
        cs = ax2.contourf(Aa, Bb, Z, levels=15, cmap="viridis")
        ax2.contour(Aa, Bb, Z, levels=15, colors="k", linewidths=0.4)
        fig.colorbar(cs, ax=ax2, label=fit.response)
        ax2.set_xlabel(_label(factors, a))
        ax2.set_ylabel(_label(factors, b))
        others = [x for x in fit.factors if x not in (a, b)]
        fig.suptitle(f"{fit.response}: {a} x {b}" + (f" ({', '.join(others)} at centre)" if others else ""))
        paths.append(_save(fig, out_dir / f"{prefix}_surface_{a}_{b}.png"))
    return paths


def solutions_plot(solutions: pd.DataFrame, factors: pd.DataFrame, path) -> Path:
    """Parallel-coordinates view of the target-hitting set (coded units), to show it is a set."""
    names = list(factors["factor"])
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for _, row in solutions.iterrows():
        ax.plot(names, [row[f"coded_{n}"] for n in names], color="tab:blue", alpha=0.4, lw=1)
    ax.set_ylim(-1.05, 1.05)
    ax.set_ylabel("coded level")
    ax.set_title(f"{len(solutions)} solutions that hit the target")
    return _save(fig, path)

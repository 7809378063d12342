"""The rounds figure: each refinement round's mean angle and 95 % interval against target +- tolerance."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def rounds_figure(table: pd.DataFrame, summary: dict, out_png) -> None:
    fig, ax = plt.subplots(figsize=(6.5, 4))
    t, tol = summary["target_deg"], summary["tolerance_deg"]
    ax.axhspan(t - tol, t + tol, color="tab:green", alpha=0.15, label=f"target {t:g} +- {tol:g} deg")
    ax.axhline(t, color="tab:green", lw=1)
    if len(table):
        err = [table["mean_deg"] - table["ci95_low_deg"], table["ci95_high_deg"] - table["mean_deg"]]
        ax.errorbar(table["round"], table["mean_deg"], yerr=err, fmt="o", capsize=4, color="tab:blue",
                    label="round mean, 95 % interval")
        for r in table.itertuples():
            ax.annotate(f"s={r.position:+.2f}, n={r.seeds}", (r.round, r.mean_deg), fontsize=7,
                        textcoords="offset points", xytext=(6, 4))
    ax.set_xlabel("round")
    ax.set_ylabel("angle of repose (deg)")
    ax.set_title(f"Refinement: {summary['status']} ({summary['rounds']} rounds, {summary['refine_runs']} runs)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)

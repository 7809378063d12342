"""The convergence figure: each variant's mean angle +- sd over the seeds, with every run."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def convergence_figure(table: pd.DataFrame, runs: pd.DataFrame, measure: str, out_png) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    labels = [f"{r.profile}\n{r.variant}" for r in table.itertuples()]
    ax.errorbar(range(len(table)), table.mean_angle_deg, yerr=table.sd_angle_deg, fmt="o", capsize=4)
    for i, r in enumerate(table.itertuples()):
        pts = runs[(runs.profile == r.profile) & (runs.variant == r.variant)].angle_deg
        ax.plot([i] * len(pts), pts, "x", color="0.5")
    ax.set_xticks(range(len(table)), labels, fontsize=8)
    ax.set_ylabel(f"angle of repose, {measure} (deg)")
    ax.set_title(f"one knob refined at a time; mean +- sd over {len(set(runs.seed))} seeds (x: runs)")
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)
    plt.close(fig)

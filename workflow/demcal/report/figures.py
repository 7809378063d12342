"""Figures of the study report: every run's pile on one sheet, and the verification bars."""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def pile_montage(detail: pd.DataFrame, stage_dir, measure: str, out_png) -> None:
    """Each run's pile image (front view with its fitted flank lines), labelled with its angle.

    Design stages name runs by id (runs/01/pile.png), verification by seed (runs/3001/pile.png)."""
    key = "seed" if "run" not in detail else "run"
    ids = [(f"{int(v):02d}" if key == "run" else str(int(v))) for v in detail[key]]
    cols = min(6, len(ids))
    rows = math.ceil(len(ids) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.2 * rows), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, rid, (_, r) in zip(axes.flat, ids, detail.iterrows()):
        ax.imshow(plt.imread(Path(stage_dir) / "runs" / rid / "pile.png"))
        ax.set_title(f"{key} {rid}: {r[measure]:.1f} deg", fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def verification_figure(detail: pd.DataFrame, summary: dict, measure: str, out_png) -> None:
    """The angle of each verification seed against the target, the mean and the model's prediction."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.bar([str(x) for x in detail["seed"]], detail[measure], color="tab:blue", label="simulated (per seed)")
    ax.axhline(summary["target_deg"], color="k", lw=2, label=f"measured target {summary['target_deg']:.2f}")
    ax.axhline(summary["simulated_mean_deg"], color="tab:red", ls="--",
               label=f"simulated mean {summary['simulated_mean_deg']:.2f} "
                     f"({summary['relative_error_percent']:.1f} % off)")
    ax.axhline(summary["predicted_deg"], color="tab:green", ls=":",
               label=f"model prediction {summary['predicted_deg']:.2f}")
    ax.set_xlabel("seed")
    ax.set_ylabel("angle of repose (deg)")
    ax.set_ylim(0, max(detail[measure].max(), summary["target_deg"]) * 1.3)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("Verification at the calibrated parameters")
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)

"""Figures of the mat test: one broken mat (side view), the seeds' stress curves against the
measurement, and the seeds' mats on one sheet."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from demcal.bending.summary import mean_curve  # noqa: E402


def render_mat(particles_csv: Path, bonds_csv: Path, out_png: Path, title=""):
    """Side view (x-z) of the mat: particles as discs, intact bonds grey, broken bonds red."""
    import pandas as pd
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle

    p = pd.read_csv(particles_csv)
    b = pd.read_csv(bonds_csv)
    broken_ids = set(b.loc[b.intact == 0, "id1"]) | set(b.loc[b.intact == 0, "id2"])
    fig, ax = plt.subplots(figsize=(8, 3.2))
    order = p.sort_values("y")
    discs = [Circle((r.x * 1e3, r.z * 1e3), r.radius * 1e3) for r in order.itertuples()]
    colours = ["#e8a07a" if i in broken_ids else "#b9b9b9" for i in order.id]
    ax.add_collection(PatchCollection(discs, facecolor=colours, edgecolor="#555555", linewidth=0.3, alpha=0.8))
    for flag, colour, lw in ((1, "#2b6f2b", 0.5), (0, "#d00000", 1.2)):
        sel = b[b.intact == flag]
        segs = [((r.x1 * 1e3, r.z1 * 1e3), (r.x2 * 1e3, r.z2 * 1e3)) for r in sel.itertuples()]
        ax.add_collection(LineCollection(segs, colors=colour, linewidths=lw,
                                         label=f"{'intact' if flag else 'broken'} bonds ({len(sel)})"))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def curves_figure(runs: list[dict], summary: dict, measured, profile: str, out_png) -> None:
    """Each seed's stress curve, their pointwise mean, and the measured curve / peak."""
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for r in runs:
        d, st = r["curve"]
        ax.plot(d * 1e3, st / 1e3, lw=1, label=f"seed {r['seed']}: {r['bending_strength_Pa'] / 1e3:.1f} kPa")
    if len(runs) > 1:
        x, y = mean_curve([r["curve"] for r in runs])
        ax.plot(x * 1e3, y / 1e3, "k--", lw=1.5, label="pointwise mean of the seeds' curves")
    if measured is not None:
        ax.plot(measured[0] * 1e3, measured[1] / 1e3, color="tab:red", lw=2, label="measured curve")
    if summary["measured_strength_Pa"] is not None:
        ax.axhline(summary["measured_strength_Pa"] / 1e3, color="tab:red", ls=":",
                   label=f"measured peak {summary['measured_strength_Pa'] / 1e3:.1f} kPa")
    if summary["paper_simulated_strength_Pa"] is not None:
        ax.axhline(summary["paper_simulated_strength_Pa"] / 1e3, color="tab:green", ls="-.",
                   label=f"paper simulated {summary['paper_simulated_strength_Pa'] / 1e3:.1f} kPa")
    ax.set_xlabel("pin displacement (mm)")
    ax.set_ylabel("bending stress (kPa)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(f"Three-point bending at the calibrated parameters ({profile}): mean strength "
                 f"{summary['mean_strength_Pa'] / 1e3:.1f} kPa over {summary['n_repeats']} seeds", fontsize=9)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def mats_sheet(mat_pngs, out_png) -> None:
    """One broken mat per seed, stacked (each picture is a wide side view)."""
    cols = 1 if len(mat_pngs) < 4 else 2
    rows = math.ceil(len(mat_pngs) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(7 * cols, 2.9 * rows), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, mat in zip(axes.flat, mat_pngs):
        ax.imshow(plt.imread(mat))
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)

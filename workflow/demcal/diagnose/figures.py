"""Figures of a diagnosis: recorded against simulated, with the flagged segments shaded.

pile_figure     height against radius: simulated mean +- 1 sd band over seeds, each recorded
                replicate as a line, every profile centred on its area centroid (as the segments
                are); the toe/flank/crest bands of a flagged segment shaded red
curves_figure   compression force against time and bending stress against displacement, every
                seed and replicate; a flagged segment's name in red in the panel title
scalars_figure  one panel per scalar segment: the seeds as dots, the recorded mean (and its sd
                when known)
misfit_figure   per segment, the squared standardised residual before and after a diagnosis'
                refit (flagged segments in red): where the refitted mechanism removed the misfit
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from demcal.diagnose.pile import CREST, MID, PROFILE_GRID, TOE, _sorted, centroid, heights_on_grid  # noqa: E402

SIM, REC, FLAG = "tab:blue", "black", "tab:red"


def flagged_segments(rows: list[dict], test: str) -> set[str]:
    return {r["segment"] for r in rows if r["test"] == test and r["flagged"]}


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def pile_figure(sim_profiles, rec_profiles, rows: list[dict], path: Path) -> Path:
    extent = max(np.abs(_sorted(p)[0] - centroid(*_sorted(p))).max() for p in [*sim_profiles, *rec_profiles])
    grid = np.linspace(-extent, extent, PROFILE_GRID)
    sim = heights_on_grid(sim_profiles, grid)
    rec = heights_on_grid(rec_profiles, grid)
    mean, sd = sim.mean(axis=0), sim.std(axis=0, ddof=1)
    frac = mean / mean.max()
    bands = {"toe": frac < TOE, "lower flank": (frac >= TOE) & (frac < MID),
             "upper flank": (frac >= MID) & (frac <= CREST), "crest": frac > CREST}
    flagged = flagged_segments(rows, "pile")
    fig, ax = plt.subplots(figsize=(8, 4))
    step = grid[1] - grid[0]
    for name, sel in bands.items():
        if name in flagged:
            for x in grid[sel]:
                ax.axvspan((x - step / 2) * 1e3, (x + step / 2) * 1e3, color=FLAG, alpha=0.15, lw=0)
    ax.fill_between(grid * 1e3, (mean - sd) * 1e3, (mean + sd) * 1e3, color=SIM, alpha=0.3,
                    label=f"simulated mean +- 1 sd ({len(sim_profiles)} seeds)")
    ax.plot(grid * 1e3, mean * 1e3, color=SIM)
    for i, h in enumerate(rec):
        ax.plot(grid * 1e3, h * 1e3, color=REC, lw=0.9, ls="-" if i == 0 else "--",
                label=f"recorded ({len(rec_profiles)} replicates)" if i == 0 else None)
    others = sorted(flagged - set(bands) - {"repose angle"})  # the angle has its own figure (scalars)
    shown = sorted(flagged - {"repose angle"})
    title = "pile profile" + (f"; flagged: {', '.join(shown)}" if shown else "; no profile segment flagged")
    ax.set_title(title, color=FLAG if shown else REC, fontsize=10)
    if others:
        ax.text(0.01, 0.97, "whole-profile segments flagged: " + ", ".join(others), transform=ax.transAxes,
                va="top", color=FLAG, fontsize=8)
    ax.set_xlabel("radius from the area centroid (mm)")
    ax.set_ylabel("height (mm)")
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def curves_figure(sim_bending, rec_compression, rec_bending, rows: list[dict], path: Path) -> Path:
    panels = [p for p in (("compression", rec_compression), ("bending", rec_bending)) if p[1]]
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 4), squeeze=False)
    for ax, (test, rec) in zip(axes[0], panels):
        flagged = flagged_segments(rows, test)
        sims = [b.compression if test == "compression" else b.bending for b in sim_bending]
        for i, c in enumerate(sims):
            x, y = (c.time_s, c.force_N) if test == "compression" else (c.displacement_m * 1e3, c.stress_Pa / 1e3)
            ax.plot(x, y, color=SIM, lw=0.8, alpha=0.7, label=f"simulated ({len(sims)} seeds)" if i == 0 else None)
        for i, c in enumerate(rec):
            x, y = (c.time_s, c.force_N) if test == "compression" else (c.displacement_m * 1e3, c.stress_Pa / 1e3)
            ax.plot(x, y, color=REC, lw=1.0, label=f"recorded ({len(rec)})" if i == 0 else None)
        if test == "compression" and "force decay during the hold" in flagged:
            for c in rec:
                t = c.time_s[np.asarray(c.phase) == "hold"]
                ax.axvspan(t.min(), t.max(), color=FLAG, alpha=0.15, lw=0)
        ax.set_xlabel("time (s)" if test == "compression" else "pin displacement (mm)")
        ax.set_ylabel("ram force (N)" if test == "compression" else "bending stress (kPa)")
        ax.set_title(f"{test}; flagged: {', '.join(sorted(flagged))}" if flagged else f"{test}; nothing flagged",
                     color=FLAG if flagged else REC, fontsize=10)
        ax.legend(fontsize=8)
    return _save(fig, path)


def scalars_figure(segments, rows: list[dict], path: Path) -> Path:
    fig, axes = plt.subplots(1, len(segments), figsize=(3.4 * len(segments), 4.2), squeeze=False)
    for ax, seg in zip(axes[0], segments):
        flagged = seg.name in flagged_segments(rows, seg.test)
        sim, rec = np.asarray(seg.sim, float), np.asarray(seg.rec, float)
        ax.plot(np.zeros(sim.size), sim, "o", color=SIM, alpha=0.7, label=f"simulated seeds ({sim.size})")
        ax.errorbar([1], [sim.mean()], yerr=[sim.std(ddof=1)], fmt="s", color=SIM, capsize=4)
        if rec.size > 1:
            ax.plot(np.full(rec.size, 2.0), rec, "o", color=REC, alpha=0.7, label=f"recorded ({rec.size})")
        ax.errorbar([3], [rec.mean()], yerr=[rec.std(ddof=1)] if rec.size > 1 else None, fmt="s", color=REC,
                    capsize=4, label=None if rec.size > 1 else
                    f"recorded{f' mean of {seg.rec_n}' if seg.rec_n else ''} (spread unknown)")
        ax.set_xticks([0, 1, 2, 3], ["seeds", "mean\n+-sd", "recorded", "mean"], fontsize=8)
        ax.set_xlim(-0.5, 3.5)
        ax.set_title(f"{seg.test}: {seg.name}" + (" (flagged)" if flagged else ""), color=FLAG if flagged else REC,
                     fontsize=10)
        ax.set_ylabel(seg.unit)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2))  # below: never over a seed
    return _save(fig, path)


def misfit_figure(before: dict, after: dict | None, path: Path) -> Path:
    """before/after: demcal.diagnose.evidence.misfit dicts (per_segment z^2); after None: the
    baseline's bars only (nothing was refitted)."""
    names = list(before["per_segment"])
    flagged = set(before.get("flagged_names", []))
    b = np.array([before["per_segment"][n] for n in names])
    y = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(7.5, 0.32 * len(names) + 1.6))
    ax.barh(y + 0.2, b, height=0.4, color="0.6", label=f"calibrated baseline (flagged {before['flagged']:.1f}, "
                                                       f"all {before['overall']:.1f})")
    if after is not None:
        a = np.array([after["per_segment"].get(n, np.nan) for n in names])
        ax.barh(y - 0.2, a, height=0.4, color=SIM, label=f"after refit of {after.get('mechanism', '?')} "
                                                          f"(flagged {after['flagged']:.1f}, all {after['overall']:.1f})")
    else:
        ax.set_title("nothing refitted: the baseline's misfit per segment", fontsize=9)
    ax.set_yticks(y, names, fontsize=7)
    for tick, n in zip(ax.get_yticklabels(), names):
        if n in flagged:
            tick.set_color(FLAG)
    ax.set_xscale("symlog", linthresh=1.0)
    ax.axvline(1.0, color="0.3", lw=0.8, ls=":")
    ax.invert_yaxis()
    ax.set_xlabel("squared standardised residual ((recorded - simulated) / se)^2; ~1 is noise")
    ax.legend(fontsize=7, loc="lower right")
    return _save(fig, path)

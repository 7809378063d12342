"""Pile-profile segments: toe, lower flank, upper flank, crest (heights), curvature, roughness,
faces steeper than 90 deg.

A profile is any object with r_m, h_m (height against signed radius; demcal.imaging.profile.
PileProfile or simulated outlines) and optionally levels_m, outer_left_m, outer_right_m. Each
profile is centred on its area centroid (steadier than the apex, which wanders on a flat or
lumpy top) and interpolated on a common signed-radius grid. Height bands come from the MEAN
SIMULATED profile, so every profile is cut at the same radii: toe below TOE of the simulated
height, lower flank TOE..MID, upper flank MID..CREST, crest above CREST. A band's statistic is the
mean height over its grid points.

The cut is made on one side's noise, which could favour that side; a cut on the mean of all
profiles (`cut_on="all"`) cannot. Measured on 27 piles of one model at one setting
(benchmarks/pile_band_exchange.py, 2,000 random splits, 6 or 3 simulated x 5 recorded): both cuts
keep every pile segment's test at its nominal rate and any pile flag under Holm at 2.7-3.3 % (5 %
allowed), so the committed cut stays (docs/diagnosis.md, "Which pile bands").
"""
from __future__ import annotations

import numpy as np
from scipy.signal import savgol_filter

from demcal.diagnose.segments import Segment, check_replicates
from demcal.measure.flank_fit import DEFAULT_CREST_FRACTION, DEFAULT_TOE_FRACTION

TOE, MID, CREST = DEFAULT_TOE_FRACTION, 0.5, DEFAULT_CREST_FRACTION  # the angle's own toe/crest rule
PROFILE_GRID = 161  # signed-radius grid points over the whole pile
ROUGH_WINDOW = 0.2  # smoothing window for roughness, as a fraction of the flank's samples
OVERHANG_TOL_M = 0.0  # an overhang must stick out by more than this (plus one sample) to count


def _sorted(p):
    r, h = np.asarray(p.r_m, float), np.asarray(p.h_m, float)
    order = np.argsort(r)
    return r[order], h[order]


def centroid(r: np.ndarray, h: np.ndarray) -> float:
    area = np.trapezoid(h, r)
    return float(np.trapezoid(r * h, r) / area) if area > 0 else 0.0


def heights_on_grid(profiles, grid: np.ndarray) -> np.ndarray:
    rows = []
    for p in profiles:
        r, h = _sorted(p)
        rows.append(np.interp(grid, r - centroid(r, h), h, left=0.0, right=0.0))
    return np.vstack(rows)


def curvature(grid: np.ndarray, h: np.ndarray, zone: np.ndarray) -> float:
    """d2h/dr2 (1/m) of a parabola through the flank zone, both flanks folded onto |r|."""
    s = np.abs(grid[zone])
    return float(2.0 * np.polyfit(s, h[zone], 2)[0]) if s.size >= 3 else float("nan")


def roughness(p) -> float:
    """RMS height (m) about a smooth (Savitzky-Golay) curve, flank samples between toe and crest."""
    r, h = _sorted(p)
    top = h.max()
    out = []
    for side in (r < r[np.argmax(h)], r > r[np.argmax(h)]):
        rr, hh = r[side], h[side]
        keep = (hh >= TOE * top) & (hh <= CREST * top)
        hh = hh[keep]
        win = max(5, int(ROUGH_WINDOW * hh.size) | 1)
        if hh.size > win:
            out.append(hh - savgol_filter(hh, win, 2))
    return float(np.sqrt(np.mean(np.concatenate(out) ** 2))) if out else float("nan")


def overhang_fraction(p) -> float:
    """Fraction of the flank heights where the surface sticks out beyond a lower point of the
    same flank: a local face steeper than 90 deg. 0 when the profile has no per-level outline."""
    if getattr(p, "levels_m", None) is None:
        return 0.0
    count, total = 0, 0
    for outer, sign in ((np.asarray(p.outer_left_m, float), -1.0), (np.asarray(p.outer_right_m, float), 1.0)):
        s = sign * outer  # outward distance, levels from the floor up
        s = s[np.isfinite(s)]
        if s.size < 2:
            continue
        lowest_below = np.minimum.accumulate(s)[:-1]  # narrowest point of the flank below each level
        count += int((s[1:] > lowest_below + OVERHANG_TOL_M + 1e-12).sum())
        total += s.size - 1
    return count / total if total else 0.0


def pile_segments(sim_profiles, rec_profiles, *, cut_on: str = "simulated") -> list[Segment]:
    """cut_on: 'simulated' (the rule: bands from the simulated mean) or 'all' (the mean of every
    profile; benchmarks/pile_band_exchange.py measures both)."""
    if cut_on not in ("all", "simulated"):
        raise ValueError(f"cut_on={cut_on!r}: 'all' or 'simulated'")
    check_replicates(sim_profiles, rec_profiles, what="pile profile")
    extent = max(np.abs(_sorted(p)[0] - centroid(*_sorted(p))).max() for p in [*sim_profiles, *rec_profiles])
    grid = np.linspace(-extent, extent, PROFILE_GRID)
    sim, rec = heights_on_grid(sim_profiles, grid), heights_on_grid(rec_profiles, grid)
    mean = (sim if cut_on == "simulated" else np.vstack([sim, rec])).mean(axis=0)  # the band reference
    top = mean.max()
    covered = (sim > 0).any(axis=0) | (rec > 0).any(axis=0)
    frac = mean / top
    bands = {
        "toe": ("mean height of the toe (below {:.0%} of the pile height)".format(TOE), covered & (frac < TOE)),
        "lower flank": (f"mean height of the lower flank ({TOE:.0%}-{MID:.0%} of the height)", (frac >= TOE) & (frac < MID)),
        "upper flank": (f"mean height of the upper flank ({MID:.0%}-{CREST:.0%} of the height)", (frac >= MID) & (frac <= CREST)),
        "crest": (f"mean height of the crest (above {CREST:.0%} of the height)", frac > CREST),
    }
    out = []
    for name, (words, sel) in bands.items():
        out.append(Segment("pile", name, words, "m", sim[:, sel].mean(axis=1), rec[:, sel].mean(axis=1),
                           sim[:, sel], rec[:, sel]))
    zone = (frac >= TOE) & (frac <= CREST)
    out.append(Segment("pile", "profile curvature", "second derivative of height along the flanks", "1/m",
                       np.array([curvature(grid, h, zone) for h in sim]),
                       np.array([curvature(grid, h, zone) for h in rec]), up="more concave (sagging)",
                       down="more convex (bulging)"))
    out.append(Segment("pile", "roughness", "RMS height about a smooth flank", "m",
                       np.array([roughness(p) for p in sim_profiles]), np.array([roughness(p) for p in rec_profiles]),
                       up="rougher", down="smoother"))
    out.append(Segment("pile", "faces steeper than 90 deg", "fraction of flank heights under an overhang", "1",
                       np.array([overhang_fraction(p) for p in sim_profiles]),
                       np.array([overhang_fraction(p) for p in rec_profiles]), up="more overhanging", down="less overhanging"))
    return out


"""The record each laboratory test hands to the statistics: one per segment, one value per
simulation seed and per recorded replicate, and (for a stretch of curve) the curve values along
a common grid for the runs test."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demcal.errors import UserError

GRID_POINTS = 40  # per curve segment: enough for the runs test after thinning


@dataclass(frozen=True)
class Segment:
    test: str  # 'pile' | 'compression' | 'bending'
    name: str  # e.g. 'crest'
    words: str  # what the segment statistic is, in plain words
    unit: str
    sim: np.ndarray  # (m,) one value per seed
    rec: np.ndarray  # (k,) one value per recorded replicate
    sim_curve: np.ndarray | None = None  # (m, p) along the segment, for the runs test
    rec_curve: np.ndarray | None = None  # (k, p)
    rec_n: int | None = None  # repeats behind a single recorded mean whose spread is unknown
    # the resolution of one value on each side: the sampling step it is quantised by (0: a
    # continuous value). Replicates that fall on the same step agree exactly, so their spread
    # understates the noise; the statistics floor each side's variance at step^2 / 12
    # (demcal.diagnose.noise, the variance of a uniform rounding error).
    sim_step: float = 0.0
    rec_step: float = 0.0
    up: str = "higher"  # direction words for recorded > simulated, and the opposite
    down: str = "lower"


def check_replicates(sim, rec, *, what: str) -> None:
    if len(sim) < 2:
        raise UserError(f"{what}: {len(sim)} simulated seed(s); the seed noise needs at least 2")
    if len(rec) < 1:
        raise UserError(f"{what}: no recorded replicate to compare with")


def on_grid(xs: list[np.ndarray], ys: list[np.ndarray], lo: float, hi: float, n: int = GRID_POINTS):
    """Each curve linearly interpolated on n points over [lo, hi] (rows: curves)."""
    grid = np.linspace(lo, hi, n)
    return grid, np.vstack([np.interp(grid, x, y) for x, y in zip(xs, ys)])


def slope(x: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope dy/dx (NaN with fewer than 2 distinct x)."""
    if x.size < 2 or np.ptp(x) == 0:
        return float("nan")
    return float(np.polyfit(x, y, 1)[0])

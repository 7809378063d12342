"""Straight-line fit of one pile flank between its toe zone and its crest zone.

Shared by the image measurement (edge pixels of a photo or rendering) and the geometric
measurement (free-surface profile of the particles), so both angles follow the same rule:

Only the points whose height above the floor lies between ``toe_fraction`` and
``crest_fraction`` of the pile height are fitted. The toe is excluded because particles
that roll out over the floor round it off and leave a tail at nearly zero slope; the crest is
excluded because cohesion (and the last particles falling from the lifted cylinder) round the
apex off. Between the two the flank is straight, and its slope is the angle of repose.
The defaults keep the middle 70 % of the height; they are a geometric convention, not fitted
to any result.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from demcal.errors import UserError

DEFAULT_TOE_FRACTION = 0.15
DEFAULT_CREST_FRACTION = 0.85
MIN_FIT_POINTS = 3
# how far past vertical a fitted wall may lean out before it counts as rising outward: a
# cohesive column's wall scatters a few degrees either side of vertical
MAX_OVERHANG_DEG = 5.0


def check_fractions(toe_fraction: float, crest_fraction: float) -> None:
    if not (0.0 <= toe_fraction < crest_fraction <= 1.0):
        raise UserError(
            f"toe_fraction={toe_fraction} and crest_fraction={crest_fraction}: "
            "need 0 <= toe_fraction < crest_fraction <= 1 (fractions of the pile height)"
        )


@dataclass(frozen=True)
class FlankFit:
    """Line h = slope * s + intercept fitted on one flank.

    s is the horizontal distance outward from the apex, h the height above the floor, both in
    the caller's unit (pixels or metres). A pile flank descends outward, so slope < 0 and
    angle_deg = atan(-slope) in (0, 90]. The angle is measured inside the pile from the floor,
    so it runs on continuously past a vertical wall: a slightly overhanging wall (slope > 0,
    steep) gives 180 - atan(slope), a little over 90 deg.
    """

    angle_deg: float
    slope: float
    intercept: float
    n_points: int
    rms_residual: float  # RMS distance of the points from the line, in the unit of h
    r_squared: float
    h_low: float  # zone limits actually used (height)
    h_high: float
    s_low: float  # horizontal extent of the fitted points
    s_high: float

    def to_dict(self) -> dict:
        return asdict(self)


def zone_mask(h: np.ndarray, pile_height: float, toe_fraction: float, crest_fraction: float) -> np.ndarray:
    """Points whose height lies in [toe_fraction, crest_fraction] * pile_height."""
    check_fractions(toe_fraction, crest_fraction)
    h = np.asarray(h, dtype=float)
    return (h >= toe_fraction * pile_height) & (h <= crest_fraction * pile_height)


def fit_flank(
    s: np.ndarray,
    h: np.ndarray,
    *,
    pile_height: float,
    toe_fraction: float = DEFAULT_TOE_FRACTION,
    crest_fraction: float = DEFAULT_CREST_FRACTION,
    what: str = "flank",
) -> FlankFit:
    """Total-least-squares line through the flank points between toe and crest zone.

    Heights are the dependent variable because both the image edge (top pixel of each
    column) and the particle profile (top of each radial bin) are sampled at given s.
    ``what`` names the flank in error messages.
    """
    s = np.asarray(s, dtype=float)
    h = np.asarray(h, dtype=float)
    if s.shape != h.shape:
        raise ValueError("s and h must have the same shape")
    if not pile_height > 0:
        raise UserError(f"{what}: pile height is {pile_height}; no pile to measure")
    keep = zone_mask(h, pile_height, toe_fraction, crest_fraction) & np.isfinite(s) & np.isfinite(h)
    s_fit, h_fit = s[keep], h[keep]
    if s_fit.size < MIN_FIT_POINTS or (np.ptp(s_fit) == 0 and np.ptp(h_fit) == 0):
        raise UserError(
            f"{what}: only {s_fit.size} surface point(s) between {toe_fraction:g} and "
            f"{crest_fraction:g} of the pile height; need at least {MIN_FIT_POINTS} at different "
            "positions (use a finer pixel size / bin width, or wider toe/crest fractions)"
        )
    # total least squares (principal axis of the points): a flank may be anywhere from flat
    # to vertical (a cohesive pile standing like a column), and h-on-s regression fails there
    sm, hm = s_fit.mean(), h_fit.mean()
    cov = np.cov(np.vstack([s_fit - sm, h_fit - hm]))
    evals, evecs = np.linalg.eigh(cov)
    ds, dh = evecs[:, np.argmax(evals)]
    slope = dh / ds if abs(ds) > 1e-12 * abs(dh) else -1e12 * np.sign(dh * ds or 1.0)
    slope = float(np.clip(slope, -1e12, 1e12))
    intercept = float(hm - slope * sm)
    normal = np.array([-dh, ds])
    perp = (np.vstack([s_fit - sm, h_fit - hm]).T @ normal)
    ss_res = float(np.sum(perp ** 2))
    ss_tot = float(np.sum((s_fit - sm) ** 2 + (h_fit - hm) ** 2))
    resid = perp
    angle = math.degrees(math.atan(-slope)) if slope <= 0 else 180.0 - math.degrees(math.atan(slope))
    if angle > 90.0 + MAX_OVERHANG_DEG:
        # no pile flank rises outward (a ragged or hollow profile, or the wrong region); an
        # angle of repose cannot come from it, so refuse it instead of reporting nonsense
        raise UserError(f"{what}: the fitted line rises outward (slope {slope:+.3g}, {angle:.1f} deg "
                        "from the floor inside the pile); no descending flank between toe and crest")
    return FlankFit(
        angle_deg=angle,
        slope=float(slope),
        intercept=float(intercept),
        n_points=int(s_fit.size),
        rms_residual=math.sqrt(ss_res / s_fit.size),
        r_squared=1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan"),
        h_low=toe_fraction * pile_height,
        h_high=crest_fraction * pile_height,
        s_low=float(s_fit.min()),
        s_high=float(s_fit.max()),
    )

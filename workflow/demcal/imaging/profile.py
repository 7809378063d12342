"""Whole free-surface profile of a pile in a front-view image (height against radius, both flanks).

:func:`demcal.imaging.pile_image.measure_image_angle` already finds the pile (threshold, contour,
upper edge) and fits the flanks; this module only turns what it found into a profile in metres,
so photos and renderings share one thresholding/edge code path. It adds one step the angle does
not need: levelling a tilted camera. A 2 deg tilt moves the flank heights by more than a particle
radius on a 0.1 m pile, so the pile's base (a straight line on the floor) is fitted and the image
rotated until that line is horizontal, before the pile is measured.

Coordinates of a profile: ``r_m`` signed horizontal distance from the apex (negative = left flank,
image left), ``h_m`` height above the floor; ``levels_m`` heights with the outermost pile point
of each flank at that height (``outer_left_m`` <= 0 <= ``outer_right_m``): these see overhangs
(faces steeper than 90 deg) that a height-per-column profile cannot.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from demcal.errors import UserError
from demcal.imaging.pile_image import (
    DEFAULT_BLUR_PX,
    ImageAngleResult,
    binarize,
    largest_region,
    measure_image_angle,
    to_gray_u8,
)

MAX_TILT_DEG = 10.0  # a larger base slope is not a camera tilt but a wrong floor or a slope
_BASE_CORE = 0.8  # fraction of the base width used for the tilt fit: toes are rounded blobs


@dataclass(frozen=True)
class PileProfile:
    r_m: np.ndarray = field(repr=False)  # one point per image column, sorted by r
    h_m: np.ndarray = field(repr=False)
    levels_m: np.ndarray = field(repr=False)  # one per image row from the floor up
    outer_left_m: np.ndarray = field(repr=False)  # NaN where that flank has no pixel at the level
    outer_right_m: np.ndarray = field(repr=False)
    pixel_size_m: float
    tilt_deg: float  # the camera tilt that was removed (0 when levelling was off)
    pile_height_m: float
    angle: ImageAngleResult = field(repr=False)  # the flank fits on the levelled image

    @property
    def angle_deg(self) -> float:
        return self.angle.angle_deg

    def to_dict(self) -> dict:
        return {"pixel_size_m": self.pixel_size_m, "tilt_deg": self.tilt_deg,
                "pile_height_m": self.pile_height_m, "angle_deg": self.angle_deg,
                "angle_left_deg": self.angle.angle_left_deg, "angle_right_deg": self.angle.angle_right_deg,
                "r_m": self.r_m.tolist(), "h_m": self.h_m.tolist()}


def base_tilt_deg(image: np.ndarray, *, polarity: str = "auto", blur_px: int = DEFAULT_BLUR_PX) -> float:
    """Slope of the pile's base line, degrees (positive: the base falls to the image right).

    The lowest pile pixel of every column over the middle 80 % of the base lies on the floor;
    a least-squares line through them gives the tilt (the toes are left out: rolled particles
    round them off).
    """
    mask, _, _ = binarize(to_gray_u8(image), polarity=polarity, blur_px=blur_px)
    filled, _ = largest_region(mask)
    on = filled > 0
    cols = np.flatnonzero(on.any(axis=0))
    bottom = on.shape[0] - 1 - np.argmax(on[::-1, cols], axis=0)
    width = cols.max() - cols.min()
    core = np.abs(cols - 0.5 * (cols.min() + cols.max())) <= 0.5 * _BASE_CORE * width
    if core.sum() < 10:
        raise UserError("pile base narrower than 10 pixels: cannot level the image (give a floor_row)")
    slope = np.polyfit(cols[core], bottom[core], 1)[0]
    return math.degrees(math.atan(slope))


def level_image(image: np.ndarray, tilt_deg: float) -> np.ndarray:
    """Rotate the grayscale image so that a base of slope tilt_deg becomes horizontal.

    Corners that come in from outside are filled with the background (the median of the top row:
    a pile stands on the floor, the top row is sky), so they cannot join the pile.
    """
    gray = to_gray_u8(image)
    rows, cols = gray.shape
    fill = int(np.median(gray[0, :]))
    # cv2 angles are counter-clockwise on screen; a base falling to the right needs exactly that
    rot = cv2.getRotationMatrix2D((cols / 2.0, rows / 2.0), tilt_deg, 1.0)
    return cv2.warpAffine(gray, rot, (cols, rows), flags=cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_CONSTANT, borderValue=fill)


def pile_profile(image: np.ndarray, *, pixel_size_m: float, level: bool = True,
                 floor_row: int | None = None, **measure_kw) -> PileProfile:
    """Profile of the pile in a front-view image, in metres.

    level: fit and remove a camera tilt (ignored when floor_row is given: a floor row says the
    floor is a horizontal image row). Other keywords go to measure_image_angle.
    """
    if not pixel_size_m or not pixel_size_m > 0 or not math.isfinite(pixel_size_m):
        raise UserError(f"pixel_size_m={pixel_size_m}: need a positive pixel size in metres")
    tilt = 0.0
    if level and floor_row is None:
        tilt = base_tilt_deg(image, polarity=measure_kw.get("polarity", "auto"),
                             blur_px=measure_kw.get("blur_px", DEFAULT_BLUR_PX))
        if abs(tilt) > MAX_TILT_DEG:
            raise UserError(f"pile base slopes {tilt:.1f} deg: more than a camera tilt "
                            f"(> {MAX_TILT_DEG:g} deg); give floor_row or level the photo")
        if abs(tilt) > 0.05:  # below a twentieth of a degree, resampling costs more than it gains
            image = level_image(image, tilt)
    res = measure_image_angle(image, floor_row=floor_row, pixel_size_m=pixel_size_m, **measure_kw)
    px = float(pixel_size_m)
    # column j spans [j, j+1) and apex_col is a mean of column indices: both refer to left edges,
    # so their difference is the distance between pixel centres
    r = (res.edge_cols - res.apex_col) * px
    h = (res.floor_row + 1 - res.edge_rows) * px
    levels, left, right = _outer_per_level(res)
    return PileProfile(r_m=r, h_m=h, levels_m=levels * px, outer_left_m=left * px, outer_right_m=right * px,
                       pixel_size_m=px, tilt_deg=tilt, pile_height_m=res.pile_height_px * px, angle=res)


def _outer_per_level(res: ImageAngleResult):
    """Outermost contour pixel on each side of the apex for every row, from the floor up."""
    cols, rows = res.contour[:, 0].astype(float), res.contour[:, 1]
    top, floor = int(rows.min()), res.floor_row
    row_ids = np.arange(floor, top - 1, -1)
    left = np.full(row_ids.size, np.nan)
    right = np.full(row_ids.size, np.nan)
    for k, row in enumerate(row_ids):
        c = cols[rows == row]
        lo, hi = c[c < res.apex_col], c[c > res.apex_col]
        if lo.size:
            left[k] = lo.min() - res.apex_col
        if hi.size:
            right[k] = hi.max() - res.apex_col
    return (floor + 1 - row_ids).astype(float) - 0.5, left, right  # level = row centre height

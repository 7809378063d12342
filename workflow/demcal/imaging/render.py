"""Orthographic front-view silhouette of the simulated pile, to measure it like a lab photo.

Image geometry (deterministic, from the particles and pixel_size_m only):
- horizontal image axis u = x cos(phi) + y sin(phi) for view_axis 'y' (viewer looks along y,
  phi = azimuth_deg); view_axis 'x' is the same with phi + 90 deg (u = y at azimuth 0).
  Column grows with u, so the image's left flank is the pile's negative-u side.
- the cylinder axis (u = 0) is the middle of the image: the image spans +-(max |u| + radius + margin).
- the floor z = 0 is the bottom edge of the last row, so floor_row = image.shape[0] - 1.
- background white (255), spheres black (0): every pixel whose centre lies inside a sphere's disc.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from demcal.errors import UserError
from demcal.imaging.pile_image import ImageAngleResult, measure_image_angle
from demcal.measure import angle_summary

BACKGROUND = 255
PILE = 0
MAX_PIXELS = 50_000_000  # a larger image means pixel_size_m was given in the wrong unit
_CHUNK_CELLS = 4_000_000  # spheres x stencil pixels handled per numpy step (memory bound)


def front_view_floor_row(image: np.ndarray) -> int:
    """Floor row of a :func:`render_front_view` image (the floor is the bottom image edge)."""
    return int(image.shape[0]) - 1


def render_front_view(
    particles: pd.DataFrame,
    *,
    pixel_size_m: float,
    view_axis: str = "y",
    azimuth_deg: float = 0.0,
    margin_m: float | None = None,
) -> np.ndarray:
    """Silhouette of the spheres projected on the vertical plane through the axis; uint8 2-D.

    margin_m: empty space left, right and above the pile (default 5 median particle diameters
    or 10 pixels, whichever is larger), so the pile never touches the image border.
    """
    if not pixel_size_m or pixel_size_m <= 0:
        raise UserError(f"pixel_size_m={pixel_size_m}: need a positive pixel size in metres")
    if view_axis not in ("x", "y"):
        raise UserError(f"view_axis={view_axis!r}: use 'y' (u = x at azimuth 0) or 'x' (u = y)")
    for col in ("x", "y", "z", "radius"):
        if col not in particles.columns:
            raise UserError(f"particle table has no column '{col}' (load it with demcal.measure.particles.load_particles)")
    if len(particles) == 0:
        raise UserError("particle table is empty: nothing to render")
    x, y, z, r = (particles[c].to_numpy(dtype=float) for c in ("x", "y", "z", "radius"))
    phi = math.radians(azimuth_deg + (90.0 if view_axis == "x" else 0.0))
    u = x * math.cos(phi) + y * math.sin(phi)
    if margin_m is None:
        margin_m = max(10.0 * float(np.median(r)), 10.0 * pixel_size_m)
    half_width = float(np.max(np.abs(u) + r)) + margin_m
    top = float(np.max(z + r)) + margin_m
    n_cols = 2 * math.ceil(half_width / pixel_size_m)
    n_rows = math.ceil(top / pixel_size_m)
    if n_rows * n_cols > MAX_PIXELS:
        raise UserError(
            f"pixel_size_m={pixel_size_m} gives a {n_cols} x {n_rows} image; use a larger pixel size "
            "(metres, e.g. a fifth of the particle radius)"
        )
    img = np.full((n_rows, n_cols), BACKGROUND, np.uint8)
    # continuous pixel coordinates: column j spans [j, j+1) (u = 0 at n_cols/2), row i spans
    # [i, i+1) with the floor z = 0 at n_rows
    _fill_discs(img, u / pixel_size_m + n_cols / 2, n_rows - z / pixel_size_m, r / pixel_size_m)
    return img


def _fill_discs(img: np.ndarray, cx: np.ndarray, cy: np.ndarray, rad: np.ndarray) -> None:
    """Set to PILE every pixel whose centre lies inside a disc (exact, no anti-aliasing).

    OpenCV's cv2.circle draws discs about one pixel too wide; the pixel-centre test keeps the
    silhouette true to scale, which the pile height and the toe/crest zones rely on.
    """
    k = int(np.ceil(rad.max())) + 1
    off = np.arange(-k, k + 1)
    dj, di = (a.ravel() for a in np.meshgrid(off, off))
    n_rows, n_cols = img.shape
    chunk = max(1, _CHUNK_CELLS // dj.size)
    for start in range(0, cx.size, chunk):
        sl = slice(start, start + chunk)
        j = np.floor(cx[sl]).astype(np.int64)[:, None] + dj
        i = np.floor(cy[sl]).astype(np.int64)[:, None] + di
        inside = (j + 0.5 - cx[sl, None]) ** 2 + (i + 0.5 - cy[sl, None]) ** 2 <= rad[sl, None] ** 2
        inside &= (j >= 0) & (j < n_cols) & (i >= 0) & (i < n_rows)
        img[i[inside], j[inside]] = PILE


@dataclass(frozen=True)
class FrontViewsResult:
    angle_deg: float  # mean over views of the per-view mean angle
    angle_left_deg: float
    angle_right_deg: float
    spread_deg: float  # sample std of all flank angles (2 per view)
    azimuths_deg: tuple[float, ...]  # the views measured (skipped ones left out)
    views: list[ImageAngleResult]
    skipped: list = field(default_factory=list)  # why a view could not be measured

    def to_dict(self) -> dict:
        return {
            **angle_summary(self),
            "azimuths_deg": list(self.azimuths_deg),
            "skipped": list(self.skipped),
            "views": [{"azimuth_deg": a, **v.to_dict()} for a, v in zip(self.azimuths_deg, self.views)],
        }


def measure_front_views(
    particles: pd.DataFrame,
    *,
    pixel_size_m: float,
    azimuths_deg: tuple[float, ...] = (0.0, 45.0, 90.0, 135.0),
    margin_m: float | None = None,
    **measure_kw,
) -> tuple[FrontViewsResult, list[np.ndarray]]:
    """Render one front view per azimuth, measure each with the photo pipeline, average.

    Returns the result and the rendered images (to annotate / save). The default azimuths
    match the 4 diameters of :func:`demcal.measure.pile_geometry.geometric_angle`.
    """
    views, images, used, skipped = [], [], [], []
    for az in azimuths_deg:
        img = render_front_view(particles, pixel_size_m=pixel_size_m, azimuth_deg=az, margin_m=margin_m)
        try:
            views.append(measure_image_angle(img, floor_row=front_view_floor_row(img), pixel_size_m=pixel_size_m, **measure_kw))
        except UserError as exc:
            # as in the geometric measurement: one ragged view is reported, not fatal
            skipped.append(f"rendered front view at azimuth {az:g} deg: {exc}")
            continue
        images.append(img)
        used.append(float(az))
    if len(views) * 2 < len(azimuths_deg):
        raise UserError(f"image angle: only {len(views)} of {len(azimuths_deg)} front views could be "
                        "measured; " + "; ".join(skipped))
    flanks = np.array([a for v in views for a in (v.angle_left_deg, v.angle_right_deg)])
    result = FrontViewsResult(
        angle_deg=float(np.mean([v.angle_deg for v in views])),
        angle_left_deg=float(np.mean([v.angle_left_deg for v in views])),
        angle_right_deg=float(np.mean([v.angle_right_deg for v in views])),
        spread_deg=float(flanks.std(ddof=1)) if flanks.size > 1 else 0.0,
        azimuths_deg=tuple(used),
        views=views,
        skipped=skipped,
    )
    return result, images

"""Angle of repose from a front-view image of a pile: ONE pipeline for real photos and renderings.

Lab method (paper): binarise the front-view photo, extract the edge contour, fit straight lines
to the contour pixels. Steps here:

1. grayscale, Gaussian blur (suppresses sensor noise / gaps between particles before thresholding)
2. Otsu threshold; polarity 'dark' (pile darker than background), 'light', or 'auto' (the
   class that owns the top border is background: a pile stands on the floor, not at the top)
3. morphological opening (drops speckle) then closing (fills gaps between surface particles)
4. keep the largest contour, filled (holes inside the pile do not matter)
5. upper edge: for every image column the top-most pile pixel
6. floor row: the lowest pile row, or ``floor_row`` given (rows below it are not pile)
7. split at the apex (middle of the highest columns); each flank fitted with the shared
   toe/crest rule of :mod:`demcal.measure.flank_fit`
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from demcal.errors import UserError
from demcal.measure.flank_fit import DEFAULT_CREST_FRACTION, DEFAULT_TOE_FRACTION, FlankFit, fit_flank

DEFAULT_BLUR_PX = 5
MIN_AREA_FRACTION = 0.001  # a "pile" smaller than 0.1 % of the image is noise, not a pile

Line = tuple[tuple[float, float], tuple[float, float]]  # ((col0, row0), (col1, row1)), pixels


@dataclass(frozen=True)
class ImageAngleResult:
    angle_deg: float  # mean of the two flanks
    angle_left_deg: float  # left = low column numbers
    angle_right_deg: float
    left: FlankFit  # s, h in pixels (s outward from the apex, h above the floor)
    right: FlankFit
    left_line: Line  # fitted lines in image coordinates, from floor to apex height
    right_line: Line
    edge_cols: np.ndarray = field(repr=False)  # upper edge: column -> top-most pile row
    edge_rows: np.ndarray = field(repr=False)
    contour: np.ndarray = field(repr=False)  # (N, 2) col,row of the largest contour
    floor_row: int = 0
    apex_col: float = 0.0
    apex_row: int = 0
    pile_height_px: float = 0.0
    threshold: float = 0.0  # Otsu threshold on the blurred grayscale
    polarity: str = "dark"  # the one used ('auto' resolved)
    toe_fraction: float = DEFAULT_TOE_FRACTION
    crest_fraction: float = DEFAULT_CREST_FRACTION
    pixel_size_m: float | None = None

    @property
    def pile_height_m(self) -> float | None:
        return None if self.pixel_size_m is None else self.pile_height_px * self.pixel_size_m

    def to_dict(self) -> dict:
        """JSON-ready summary (no pixel arrays)."""
        return {
            "angle_deg": self.angle_deg,
            "angle_left_deg": self.angle_left_deg,
            "angle_right_deg": self.angle_right_deg,
            "left": self.left.to_dict(),
            "right": self.right.to_dict(),
            "left_line": self.left_line,
            "right_line": self.right_line,
            "floor_row": self.floor_row,
            "apex_col": self.apex_col,
            "apex_row": self.apex_row,
            "pile_height_px": self.pile_height_px,
            "pile_height_m": self.pile_height_m,
            "pixel_size_m": self.pixel_size_m,
            "threshold": self.threshold,
            "polarity": self.polarity,
            "toe_fraction": self.toe_fraction,
            "crest_fraction": self.crest_fraction,
            "units": "s, h, residuals in pixels",
        }


def to_gray_u8(image: np.ndarray) -> np.ndarray:
    """Any 2-D / BGR / BGRA array of bool, int or float -> 2-D uint8 grayscale."""
    img = np.asarray(image)
    if img.size == 0 or img.ndim not in (2, 3):
        raise UserError(f"image has shape {img.shape}: need a non-empty 2-D grayscale or 3-D colour image")
    if img.ndim == 3:
        if img.shape[2] == 1:
            img = img[:, :, 0]
        elif img.shape[2] in (3, 4):
            img = img[:, :, :3]
        else:
            raise UserError(f"image has {img.shape[2]} channels: need 1, 3 (BGR) or 4 (BGRA)")
    if img.dtype == bool:
        img = img.astype(np.uint8) * 255
    elif img.dtype == np.uint16:
        img = (img // 257).astype(np.uint8)
    elif img.dtype != np.uint8:
        f = img.astype(float)
        if not np.isfinite(f).all():
            raise UserError("image has NaN or infinite pixels")
        scale = 255.0 if f.min() >= 0 and f.max() <= 1 else 1.0  # floats in [0, 1] are common
        img = np.clip(np.rint(f * scale), 0, 255).astype(np.uint8)
    if img.ndim == 3:
        img = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_BGR2GRAY)
    return np.ascontiguousarray(img)


def binarize(gray: np.ndarray, *, polarity: str = "auto", blur_px: int = DEFAULT_BLUR_PX,
             morph_px: int | None = None) -> tuple[np.ndarray, float, str]:
    """Pile mask (uint8 0/255), Otsu threshold, and the polarity used."""
    if polarity not in ("auto", "dark", "light"):
        raise UserError(f"polarity={polarity!r}: use 'dark' (pile darker than background), 'light' or 'auto'")
    if int(gray.max()) == int(gray.min()):
        raise UserError(f"image is uniform (every pixel = {int(gray.min())}): no pile to find")
    if blur_px and blur_px > 1:
        k = int(blur_px) | 1  # Gaussian kernel must be odd
        gray = cv2.GaussianBlur(gray, (k, k), 0)
    thr, light = cv2.threshold(gray, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    if polarity == "auto":
        # background owns the top row and the upper third of both sides
        n = max(1, gray.shape[0] // 3)
        border = np.concatenate([light[0, :], light[:n, 0], light[:n, -1]])
        polarity = "dark" if np.mean(border > 0) >= 0.5 else "light"
    mask = cv2.bitwise_not(light) if polarity == "dark" else light
    if morph_px is None:
        morph_px = max(3, round(min(gray.shape) / 200))  # ~0.5 % of the image: speckle, not pile
    if morph_px > 1:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (morph_px, morph_px))
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel)
        mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel)
    return mask, float(thr), polarity


def largest_region(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Filled mask of the largest external contour, and that contour as (N, 2) col,row."""
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    if not contours:
        raise UserError("no pile found: the binarised image has no foreground region")
    # area ties broken by contour length, then by position, so the choice is deterministic
    best = max(contours, key=lambda c: (cv2.contourArea(c), len(c), -int(c[:, 0, 1].min())))
    area = cv2.contourArea(best)
    if area < MIN_AREA_FRACTION * mask.size:
        raise UserError(
            f"no pile found: the largest region covers {area:.0f} px, under {MIN_AREA_FRACTION:.1%} "
            "of the image (is the pile in the picture? try the other polarity)"
        )
    filled = np.zeros_like(mask)
    cv2.drawContours(filled, [best], -1, 255, thickness=cv2.FILLED)
    return filled, best[:, 0, :]


def upper_edge(filled: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every column holding pile pixels: (column, top-most pile row)."""
    on = filled > 0
    cols = np.flatnonzero(on.any(axis=0))
    rows = np.argmax(on[:, cols], axis=0)
    return cols, rows


def measure_image_angle(
    image: np.ndarray,
    *,
    floor_row: int | None = None,
    pixel_size_m: float | None = None,
    toe_fraction: float = DEFAULT_TOE_FRACTION,
    crest_fraction: float = DEFAULT_CREST_FRACTION,
    polarity: str = "auto",
    blur_px: int = DEFAULT_BLUR_PX,
    morph_px: int | None = None,
) -> ImageAngleResult:
    """Angle of repose of the pile in a front-view image (photo or rendering).

    floor_row: the lowest image row that belongs to the pile (the floor is that row's bottom
    edge); default: the lowest pile row found. Everything below it is ignored, so a visible
    table or floor line can be cut off. pixel_size_m only scales the reported height.
    """
    gray = to_gray_u8(image)
    mask, thr, used = binarize(gray, polarity=polarity, blur_px=blur_px, morph_px=morph_px)
    if floor_row is not None:
        if not 0 <= floor_row < gray.shape[0]:
            raise UserError(f"floor_row={floor_row} is outside the image (rows 0..{gray.shape[0] - 1})")
        mask[floor_row + 1:, :] = 0
    filled, contour = largest_region(mask)
    if contour[:, 1].min() == 0:
        raise UserError(
            "the pile region touches the top edge of the image: wrong polarity "
            f"(used '{used}'; pass polarity='dark' or 'light') or the photo cuts through the pile"
        )
    cols, rows = upper_edge(filled)
    floor = int(np.flatnonzero(filled.any(axis=1)).max()) if floor_row is None else int(floor_row)
    h = (floor + 1 - rows).astype(float)  # pile height above the floor at each column, px
    height = float(h.max())
    apex_col = float(cols[h == height].mean())  # middle of a flat top
    fits: dict[str, FlankFit] = {}
    lines: dict[str, Line] = {}
    on = filled > 0
    pile_rows = np.flatnonzero(on.any(axis=1))
    for side, sel, sign in (("left", cols < apex_col, -1.0), ("right", cols > apex_col, 1.0)):
        s = sign * (cols[sel] - apex_col)  # outward distance from the apex, px
        # plus the outermost pile pixel of every row on this side: a steep flank has few columns
        side_cols = [np.flatnonzero(on[r, :int(apex_col)]) if sign < 0 else
                     np.flatnonzero(on[r, int(apex_col) + 1:]) + int(apex_col) + 1 for r in pile_rows]
        outer = np.array([(c.min() if sign < 0 else c.max()) if c.size else np.nan for c in side_cols])
        ok = np.isfinite(outer)
        s = np.concatenate([s, sign * (outer[ok] - apex_col)])
        hh = np.concatenate([h[sel], (floor + 1 - pile_rows[ok]).astype(float)])
        fit = fit_flank(s, hh, pile_height=height, toe_fraction=toe_fraction,
                        crest_fraction=crest_fraction, what=f"{side} flank of the image")
        fits[side] = fit
        lines[side] = _line_in_image(fit, apex_col, sign, floor, height)
    return ImageAngleResult(
        angle_deg=0.5 * (fits["left"].angle_deg + fits["right"].angle_deg),
        angle_left_deg=fits["left"].angle_deg,
        angle_right_deg=fits["right"].angle_deg,
        left=fits["left"], right=fits["right"],
        left_line=lines["left"], right_line=lines["right"],
        edge_cols=cols, edge_rows=rows, contour=contour,
        floor_row=floor, apex_col=apex_col, apex_row=int(rows.min()), pile_height_px=height,
        threshold=thr, polarity=used, toe_fraction=toe_fraction, crest_fraction=crest_fraction,
        pixel_size_m=pixel_size_m,
    )


def _line_in_image(fit: FlankFit, apex_col: float, sign: float, floor: int, height: float) -> Line:
    """Fitted line from floor (h = 0) to apex height, in (col, row); zone ends if it is flat."""
    if fit.slope != 0:
        hs = (0.0, height)
        ss = tuple((hh - fit.intercept) / fit.slope for hh in hs)
    else:
        ss = (fit.s_low, fit.s_high)
        hs = (fit.intercept, fit.intercept)
    return tuple((apex_col + sign * si, floor + 1 - hi) for si, hi in zip(ss, hs))  # type: ignore[return-value]


def annotate(image: np.ndarray, result: ImageAngleResult, *, thickness: int | None = None) -> np.ndarray:
    """BGR copy of the image with contour (green), upper edge zone (yellow), fitted lines (red), angles."""
    gray = to_gray_u8(image)
    img = np.asarray(image)
    out = img.copy() if img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8 else cv2.cvtColor(gray, cv2.COLOR_GRAY2BGR)
    out = np.ascontiguousarray(out)
    t = thickness or max(1, round(min(out.shape[:2]) / 300))
    cv2.drawContours(out, [result.contour.reshape(-1, 1, 2).astype(np.int32)], -1, (0, 200, 0), t)
    h = result.floor_row + 1 - result.edge_rows
    zone = (h >= result.left.h_low) & (h <= result.left.h_high)
    for c, r in zip(result.edge_cols[zone], result.edge_rows[zone]):
        out[int(r), int(c)] = (0, 220, 255)
    for line in (result.left_line, result.right_line):
        p0, p1 = ((round(c * 16), round(r * 16)) for c, r in line)  # shift=4: sub-pixel ends
        cv2.line(out, p0, p1, (0, 0, 255), t, cv2.LINE_AA, shift=4)
    scale = max(0.4, min(out.shape[:2]) / 600)
    text = f"L {result.angle_left_deg:.2f}  R {result.angle_right_deg:.2f}  mean {result.angle_deg:.2f} deg"
    cv2.putText(out, text, (10, int(30 * scale)), cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 255), max(1, t), cv2.LINE_AA)
    return out


def read_image(path: str | Path) -> np.ndarray:
    path = Path(path)
    if not path.is_file():
        raise UserError(f"{path}: image file not found")
    img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise UserError(f"{path}: OpenCV cannot read this file as an image (use PNG, JPEG, TIFF or BMP)")
    return img


def measure_photo(path: str | Path, out_png: str | Path | None = None, **kw) -> ImageAngleResult:
    """Measure a real photo file; with out_png, also write the annotated image there.

    Keyword arguments go to :func:`measure_image_angle` (floor_row, polarity, fractions, ...).
    """
    img = read_image(path)
    try:
        result = measure_image_angle(img, **kw)
    except UserError as exc:
        raise UserError(f"{path}: {exc}") from None
    if out_png is not None:
        write_png(out_png, annotate(img, result))
    return result


def write_png(path: str | Path, image: np.ndarray) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), image):
        raise UserError(f"{path}: could not write the image (check the folder and the .png suffix)")

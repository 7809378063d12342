"""Pile photos: the scale (mm_per_px or a reference length marked in the picture) and the profile.

The profile comes from demcal.imaging.profile, the same code that measures rendered simulated
piles, so a photo and a simulation are measured alike.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from demcal.errors import UserError
from demcal.imaging.pile_image import read_image
from demcal.imaging.profile import PileProfile, pile_profile
from demcal.recordings.schema import PHOTO_KEYS, REFERENCE_KEYS, check_keys


@dataclass(frozen=True)
class PilePhoto:
    file: str
    pixel_size_m: float
    scale_from: str  # 'mm_per_px' or 'reference'
    profile: PileProfile


def _positive(value, *, field: str, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise UserError(f"{source}: '{field}' must be a positive number, got {value!r}")
    return float(value)


def pixel_size_m(entry: dict, *, field: str, source: str) -> tuple[float, str]:
    """Metres per pixel from mm_per_px, or from a known length between two marked pixels."""
    if "mm_per_px" in entry and "reference" in entry:
        raise UserError(f"{source}: '{field}' gives both mm_per_px and reference; give one")
    if "mm_per_px" in entry:
        return _positive(entry["mm_per_px"], field=f"{field}.mm_per_px", source=source) * 1e-3, "mm_per_px"
    if "reference" not in entry:
        raise UserError(f"{source}: '{field}.mm_per_px' is missing (and no 'reference' length): "
                        "the photo's scale is unknown; give mm_per_px or reference: {length_mm, from_px, to_px}")
    ref = entry["reference"]
    check_keys(ref, REFERENCE_KEYS, where=f"{field}.reference", source=source)
    length = _positive(ref.get("length_mm"), field=f"{field}.reference.length_mm", source=source)
    pts = []
    for key in ("from_px", "to_px"):
        p = ref.get(key)
        if not (isinstance(p, list) and len(p) == 2 and all(isinstance(v, (int, float)) for v in p)):
            raise UserError(f"{source}: '{field}.reference.{key}' must be [column, row] in pixels, got {p!r}")
        pts.append(p)
    dist = math.dist(*pts)
    if dist < 10:
        raise UserError(f"{source}: '{field}.reference' spans {dist:.1f} px; mark a length of at least 10 px")
    return length / dist * 1e-3, "reference"


def load_photo(folder: Path, entry, *, field: str, source: str) -> PilePhoto:
    if isinstance(entry, str):
        entry = {"file": entry}
    check_keys(entry, PHOTO_KEYS, where=field, source=source)
    if "file" not in entry:
        raise UserError(f"{source}: '{field}.file' is missing: name the photo (PNG or JPEG) in the folder")
    path = folder / str(entry["file"])
    px, scale_from = pixel_size_m(entry, field=field, source=source)
    kw = {k: entry[k] for k in ("floor_row", "polarity") if k in entry}
    try:
        profile = pile_profile(read_image(path), pixel_size_m=px, level=bool(entry.get("level", True)), **kw)
    except UserError as exc:
        msg = str(exc)
        raise UserError(f"{source}: '{field}.file' ({path.name}): {msg.removeprefix(str(path) + ': ')}") from None
    return PilePhoto(str(path), px, scale_from, profile)

"""Geometric angle of repose straight from the particle positions (no image).

The pile is cut by ``n_half_planes`` vertical half-planes through the cylinder axis (z axis,
x = y = 0). Each half-plane keeps the particles in a slab a few diameters thick around it and
turns them into a free-surface profile h(r): the highest sphere top (z + radius) in each radial
bin. Each profile is one flank, fitted with the same toe/crest rule as the image
(:mod:`demcal.measure.flank_fit`).

Half-planes come in opposite pairs (one diameter = one front view). For the diameter at azimuth
phi, the half-plane at phi is the *right* flank and the one at phi + 180 deg the *left* flank,
matching the image convention of :func:`demcal.imaging.render.render_front_view` (image column
grows with u = x cos(phi) + y sin(phi); left = negative u).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from demcal.errors import UserError
from demcal.measure.flank_fit import (
    DEFAULT_CREST_FRACTION,
    DEFAULT_TOE_FRACTION,
    FlankFit,
    check_fractions,
    fit_flank,
)

DEFAULT_N_HALF_PLANES = 8  # 4 diameters, 45 deg apart
DEFAULT_SLAB_DIAMETERS = 3.0  # slab thick enough that every radial bin holds surface particles
DEFAULT_BIN_DIAMETERS = 1.0  # a bin narrower than a particle would sample single spheres


@dataclass(frozen=True)
class HalfPlaneProfile:
    azimuth_deg: float
    r_m: np.ndarray  # bin centres (m), only bins that hold particles
    h_m: np.ndarray  # highest sphere top in the bin (m)
    pile_height_m: float  # max of h_m: the height the toe/crest fractions refer to
    fit: FlankFit

    @property
    def angle_deg(self) -> float:
        return self.fit.angle_deg


@dataclass(frozen=True)
class PlaneAngles:
    """One diameter (= one front view at this azimuth): its left and right flank."""

    azimuth_deg: float
    angle_left_deg: float
    angle_right_deg: float


@dataclass(frozen=True)
class GeometricAngleResult:
    angle_deg: float  # mean over all half-planes
    angle_left_deg: float  # mean over the left half-planes (azimuth + 180 deg)
    angle_right_deg: float
    spread_deg: float  # sample std over all half-planes (0 for a single one)
    planes: list[PlaneAngles]
    half_planes: list[HalfPlaneProfile] = field(repr=False)
    pile_height_m: float
    slab_thickness_m: float
    bin_width_m: float
    toe_fraction: float
    crest_fraction: float
    skipped: list = field(default_factory=list)  # why a diameter could not be fitted

    def to_dict(self) -> dict:
        """JSON-ready summary (no profile arrays)."""
        return {
            "angle_deg": self.angle_deg,
            "angle_left_deg": self.angle_left_deg,
            "angle_right_deg": self.angle_right_deg,
            "spread_deg": self.spread_deg,
            "pile_height_m": self.pile_height_m,
            "slab_thickness_m": self.slab_thickness_m,
            "bin_width_m": self.bin_width_m,
            "toe_fraction": self.toe_fraction,
            "crest_fraction": self.crest_fraction,
            "planes": [vars(p) for p in self.planes],
            "skipped": list(self.skipped),
            "half_planes": [
                {"azimuth_deg": hp.azimuth_deg, "pile_height_m": hp.pile_height_m, **hp.fit.to_dict()}
                for hp in self.half_planes
            ],
        }


def surface_profile(
    x: np.ndarray, y: np.ndarray, top: np.ndarray, *, azimuth_deg: float, slab_thickness_m: float, bin_width_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Free-surface profile of one half-plane: (bin centres r, highest sphere top per bin)."""
    phi = math.radians(azimuth_deg)
    r = x * math.cos(phi) + y * math.sin(phi)  # along the half-plane
    d = -x * math.sin(phi) + y * math.cos(phi)  # distance from the plane
    sel = (r >= 0) & (np.abs(d) <= slab_thickness_m / 2)
    if not sel.any():
        return np.empty(0), np.empty(0)
    idx = np.floor(r[sel] / bin_width_m).astype(np.int64)
    h = np.full(idx.max() + 1, -np.inf)
    np.maximum.at(h, idx, top[sel])
    occupied = np.isfinite(h)
    centres = (np.arange(h.size) + 0.5) * bin_width_m
    # plus, per height bin, the outermost sphere: samples a steep flank as densely as a flat one
    zi = np.floor(top[sel] / bin_width_m).astype(np.int64)
    outer = np.full(zi.max() + 1, -np.inf)
    np.maximum.at(outer, zi, r[sel])
    has = np.isfinite(outer)
    heights = (np.arange(outer.size) + 0.5) * bin_width_m
    return (np.concatenate([centres[occupied], outer[has]]),
            np.concatenate([h[occupied], heights[has]]))


def geometric_angle(
    particles: pd.DataFrame,
    *,
    n_half_planes: int = DEFAULT_N_HALF_PLANES,
    slab_thickness_m: float | None = None,
    bin_width_m: float | None = None,
    toe_fraction: float = DEFAULT_TOE_FRACTION,
    crest_fraction: float = DEFAULT_CREST_FRACTION,
    first_azimuth_deg: float = 0.0,
) -> GeometricAngleResult:
    """Angle of repose of the pile from particle positions (columns x, y, z, radius; metres).

    ``slab_thickness_m`` and ``bin_width_m`` default to 3 and 1 median particle diameters.
    ``n_half_planes`` must be even (each diameter gives a left and a right flank).
    """
    check_fractions(toe_fraction, crest_fraction)
    if n_half_planes < 2 or n_half_planes % 2:
        raise UserError(f"n_half_planes={n_half_planes}: need an even number >= 2 (pairs of opposite flanks)")
    for col in ("x", "y", "z", "radius"):
        if col not in particles.columns:
            raise UserError(f"particle table has no column '{col}' (load it with demcal.measure.particles.load_particles)")
    if len(particles) == 0:
        raise UserError("particle table is empty: no pile to measure")
    x, y, z, rad = (particles[c].to_numpy(dtype=float) for c in ("x", "y", "z", "radius"))
    diameter = 2.0 * float(np.median(rad))
    slab = DEFAULT_SLAB_DIAMETERS * diameter if slab_thickness_m is None else float(slab_thickness_m)
    bw = DEFAULT_BIN_DIAMETERS * diameter if bin_width_m is None else float(bin_width_m)
    if not (slab > 0 and bw > 0):
        raise UserError(f"slab_thickness_m={slab} and bin_width_m={bw} must both be > 0")
    top = z + rad

    n_diam = n_half_planes // 2
    step = 360.0 / n_half_planes
    half_planes: list[HalfPlaneProfile] = []
    planes: list[PlaneAngles] = []
    skipped: list[str] = []
    for k in range(n_diam):
        phi = first_azimuth_deg + k * step
        fits, profiles = {}, {}
        try:
            for side, az in (("right", phi), ("left", phi + 180.0)):
                r, h = surface_profile(x, y, top, azimuth_deg=az, slab_thickness_m=slab, bin_width_m=bw)
                height = float(h.max()) if h.size else 0.0
                fits[side] = fit_flank(
                    r, h, pile_height=height, toe_fraction=toe_fraction, crest_fraction=crest_fraction,
                    what=f"geometric profile, half-plane at azimuth {az % 360:g} deg",
                )
                profiles[side] = HalfPlaneProfile(az % 360.0, r, h, height, fits[side])
        except UserError as exc:
            # a steep or ragged flank can leave too few surface bins in one plane; the other
            # planes still measure the pile, and the skip is reported, never hidden
            skipped.append(str(exc))
            continue
        half_planes += [profiles["right"], profiles["left"]]
        planes.append(PlaneAngles(phi % 360.0, fits["left"].angle_deg, fits["right"].angle_deg))
    if len(planes) * 2 < n_diam:
        raise UserError(f"geometric angle: only {len(planes)} of {n_diam} diameters could be fitted; "
                        + "; ".join(skipped))

    all_angles = np.array([hp.angle_deg for hp in half_planes])
    return GeometricAngleResult(
        angle_deg=float(all_angles.mean()),
        angle_left_deg=float(np.mean([p.angle_left_deg for p in planes])),
        angle_right_deg=float(np.mean([p.angle_right_deg for p in planes])),
        spread_deg=float(all_angles.std(ddof=1)) if all_angles.size > 1 else 0.0,
        planes=planes,
        half_planes=half_planes,
        pile_height_m=float(top.max()),
        slab_thickness_m=slab,
        bin_width_m=bw,
        toe_fraction=toe_fraction,
        crest_fraction=crest_fraction,
        skipped=skipped,
    )

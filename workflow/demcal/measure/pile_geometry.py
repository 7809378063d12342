"""Geometric angle of repose straight from the particle positions (no image, no pixels).

For each of ``n_half_planes // 2`` vertical planes through the cylinder axis (z axis,
x = y = 0), the spheres are projected on the plane and the exact upper outline of their discs
is computed analytically: the free surface of the pile as seen perpendicular to that plane.
Only the main body counts (the largest group of discs touching in the projection): particles
that rolled away and lie apart on the floor are not the pile, as in the image pipeline.
The outline is sampled like the image pipeline samples a photo's edge (a height for every
position along the plane, and the outermost point on each side at every height), split at
the apex into the left and the right flank, and each flank is fitted with the same toe/crest
rule as the image (:mod:`demcal.measure.flank_fit`). So the geometric angle is the photo's
angle computed from exact geometry, and the two differ only by what the OpenCV pipeline adds
(binarisation, contour, pixels): comparing them checks that pipeline on every run.

``depth_m`` limits the projection to the spheres whose centres lie within depth_m / 2 of the
plane: a thin slab gives a cross-section of the pile instead of its outline. On piles only a
few particles high a cross-section comes out several degrees flatter than the outline a camera
sees (the outline is the highest surface over the whole depth); the repose CLI reports it as
``angle_section_deg`` next to the outline angle so that the difference stays visible.

Flank convention: for the plane at azimuth phi, positions along it are
u = x cos(phi) + y sin(phi); the right flank is the positive-u side (half-plane at phi), the
left flank the negative-u side (phi + 180 deg), matching
:func:`demcal.imaging.render.render_front_view` (image column grows with u).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from demcal.errors import UserError
from demcal.measure import angle_summary
from demcal.measure.flank_fit import (
    DEFAULT_CREST_FRACTION,
    DEFAULT_TOE_FRACTION,
    FlankFit,
    check_fractions,
    fit_flank,
)

DEFAULT_N_HALF_PLANES = 8  # 4 planes, 45 deg apart: the 4 front views of the image measurement
DEFAULT_STEP_RADII = 0.2  # outline sampling step: a fifth of the median radius, the image's pixel
_CHUNK_CELLS = 4_000_000  # spheres x samples handled per numpy step (memory bound)


@dataclass(frozen=True)
class HalfPlaneProfile:
    """One flank: outline samples (s outward from the apex, h above the floor) and its fit."""

    azimuth_deg: float
    s_m: np.ndarray
    h_m: np.ndarray
    pile_height_m: float  # outline maximum in this plane: the height the toe/crest fractions refer to
    fit: FlankFit

    @property
    def angle_deg(self) -> float:
        return self.fit.angle_deg


@dataclass(frozen=True)
class PlaneAngles:
    """One plane (= one front view at this azimuth): its left and right flank."""

    azimuth_deg: float
    angle_left_deg: float
    angle_right_deg: float


@dataclass(frozen=True)
class GeometricAngleResult:
    angle_deg: float  # mean over all fitted flanks
    angle_left_deg: float  # mean over the left flanks (azimuth + 180 deg)
    angle_right_deg: float
    spread_deg: float  # sample std over all fitted flanks (0 for a single one)
    planes: list[PlaneAngles]
    half_planes: list[HalfPlaneProfile] = field(repr=False)
    pile_height_m: float
    depth_m: float | None  # None: whole pile projected (outline); else slab thickness
    step_m: float
    toe_fraction: float
    crest_fraction: float
    skipped: list = field(default_factory=list)  # why a plane could not be fitted

    def to_dict(self) -> dict:
        """JSON-ready summary (no profile arrays)."""
        return {
            **angle_summary(self),
            "pile_height_m": self.pile_height_m,
            "depth_m": self.depth_m,
            "step_m": self.step_m,
            "toe_fraction": self.toe_fraction,
            "crest_fraction": self.crest_fraction,
            "planes": [vars(p) for p in self.planes],
            "skipped": list(self.skipped),
            "half_planes": [
                {"azimuth_deg": hp.azimuth_deg, "pile_height_m": hp.pile_height_m, **hp.fit.to_dict()}
                for hp in self.half_planes
            ],
        }


def _running_max(centres: np.ndarray, heights: np.ndarray, radius: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """max_i heights_i + sqrt(radius_i^2 - (grid - centres_i)^2) over the discs covering each grid
    point (-inf where none does): the upper outline of discs, or, with the roles of the axes
    swapped, their outermost extent at each height."""
    out = np.full(grid.size, -np.inf)
    chunk = max(1, _CHUNK_CELLS // max(grid.size, 1))
    for start in range(0, centres.size, chunk):
        sl = slice(start, start + chunk)
        dx = grid[None, :] - centres[sl, None]
        r2 = radius[sl, None] ** 2 - dx**2
        val = np.where(r2 >= 0, heights[sl, None] + np.sqrt(np.clip(r2, 0.0, None)), -np.inf)
        np.maximum(out, val.max(axis=0), out=out)
    return out


def outline_flanks(u: np.ndarray, z: np.ndarray, radius: np.ndarray, *, step_m: float):
    """Outline of discs (centre u, z; radius) on the floor z = 0, split at the apex.

    Returns (height, {"left": (s, h), "right": (s, h)}) with s >= 0 outward from the apex.
    Samples: the outline height at every step along u, plus the outermost disc point on each
    side at every step in height, so a steep flank is sampled as densely as a flat one.
    """
    grid = np.arange(np.floor((u - radius).min() / step_m), np.ceil((u + radius).max() / step_m) + 1) * step_m
    h = _running_max(u, z, radius, grid)
    covered = np.isfinite(h) & (h > 0)
    grid, h = grid[covered], h[covered]
    height = float(h.max())
    apex = float(grid[h >= height - 1e-12].mean())  # middle of a flat top
    levels = (np.arange(math.floor(height / step_m)) + 0.5) * step_m
    right_u = _running_max(z, u, radius, levels)  # outermost point at each height, +u side
    left_u = -_running_max(z, -u, radius, levels)
    sides = {}
    for side, sel, outer, sign in (("left", grid < apex, left_u, -1.0), ("right", grid > apex, right_u, 1.0)):
        ok = np.isfinite(outer) & (sign * (outer - apex) > 0)
        s = np.concatenate([sign * (grid[sel] - apex), sign * (outer[ok] - apex)])
        sides[side] = (s, np.concatenate([h[sel], levels[ok]]))
    return height, sides


def main_body(u: np.ndarray, z: np.ndarray, radius: np.ndarray, *, gap_m: float) -> np.ndarray:
    """Mask of the largest group of discs that touch in the projection (within gap_m).

    Particles that rolled away and lie apart on the floor are not part of the pile: the image
    pipeline drops them by keeping the largest contour, and this is the same rule in geometry.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pts = np.column_stack([u, z])
    pairs = cKDTree(pts).query_pairs(2.0 * float(radius.max()) + gap_m, output_type="ndarray")
    if pairs.size:
        dist = np.linalg.norm(pts[pairs[:, 0]] - pts[pairs[:, 1]], axis=1)
        pairs = pairs[dist <= radius[pairs[:, 0]] + radius[pairs[:, 1]] + gap_m]
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(u.size, u.size))
    _, label = connected_components(graph, directed=False)
    area = np.bincount(label, weights=radius**2)
    return label == int(np.argmax(area))


def _check_particles(particles: pd.DataFrame) -> None:
    for col in ("x", "y", "z", "radius"):
        if col not in particles.columns:
            raise UserError(f"particle table has no column '{col}' (load it with demcal.measure.particles.load_particles)")
    if len(particles) == 0:
        raise UserError("particle table is empty: no pile to measure")


def geometric_angle(
    particles: pd.DataFrame,
    *,
    n_half_planes: int = DEFAULT_N_HALF_PLANES,
    depth_m: float | None = None,
    step_m: float | None = None,
    toe_fraction: float = DEFAULT_TOE_FRACTION,
    crest_fraction: float = DEFAULT_CREST_FRACTION,
    first_azimuth_deg: float = 0.0,
) -> GeometricAngleResult:
    """Angle of repose of the pile from particle positions (columns x, y, z, radius; metres).

    ``step_m`` defaults to a fifth of the median particle radius; ``depth_m`` to None (the
    whole pile projected: the outline a camera sees). ``n_half_planes`` must be even (each
    plane gives a left and a right flank). A plane whose flank cannot be fitted, or whose fit
    rises outward (not a pile flank), is skipped and the reason kept in ``skipped``; more than
    half the planes skipped is an error.
    """
    check_fractions(toe_fraction, crest_fraction)
    if n_half_planes < 2 or n_half_planes % 2:
        raise UserError(f"n_half_planes={n_half_planes}: need an even number >= 2 (pairs of opposite flanks)")
    _check_particles(particles)
    x, y, z, rad = (particles[c].to_numpy(dtype=float) for c in ("x", "y", "z", "radius"))
    step = DEFAULT_STEP_RADII * float(np.median(rad)) if step_m is None else float(step_m)
    if not step > 0:
        raise UserError(f"step_m={step}: the outline sampling step must be > 0 (metres)")
    if depth_m is not None and not depth_m > 0:
        raise UserError(f"depth_m={depth_m}: the slab thickness must be > 0 (metres), or None for the whole pile")

    n_planes = n_half_planes // 2
    half_planes: list[HalfPlaneProfile] = []
    planes: list[PlaneAngles] = []
    skipped: list[str] = []
    for k in range(n_planes):
        phi = first_azimuth_deg + k * 360.0 / n_half_planes
        c, s_ = math.cos(math.radians(phi)), math.sin(math.radians(phi))
        u, dist = x * c + y * s_, -x * s_ + y * c
        sel = np.ones(u.size, bool) if depth_m is None else np.abs(dist) <= depth_m / 2
        if sel.sum() < 2:
            skipped.append(f"plane at azimuth {phi % 360:g} deg: fewer than 2 spheres in the {depth_m} m slab")
            continue
        u, z_, r_ = u[sel], z[sel], rad[sel]
        body = main_body(u, z_, r_, gap_m=step)
        height, sides = outline_flanks(u[body], z_[body], r_[body], step_m=step)
        try:
            fits = {}
            for side, az in (("right", phi), ("left", phi + 180.0)):
                what = f"geometric outline, {side} flank of the plane at azimuth {phi % 360:g} deg"
                fit = fit_flank(*sides[side], pile_height=height, toe_fraction=toe_fraction,
                                crest_fraction=crest_fraction, what=what)
                fits[side] = HalfPlaneProfile(az % 360.0, *sides[side], height, fit)
        except UserError as exc:
            # a ragged plane of a small pile need not spoil the others; the skip is reported
            skipped.append(str(exc))
            continue
        half_planes += [fits["right"], fits["left"]]
        planes.append(PlaneAngles(phi % 360.0, fits["left"].angle_deg, fits["right"].angle_deg))
    if len(planes) * 2 < n_planes:
        raise UserError(f"geometric angle: only {len(planes)} of {n_planes} planes could be fitted; "
                        + "; ".join(skipped))

    all_angles = np.array([hp.angle_deg for hp in half_planes])
    return GeometricAngleResult(
        angle_deg=float(all_angles.mean()),
        angle_left_deg=float(np.mean([p.angle_left_deg for p in planes])),
        angle_right_deg=float(np.mean([p.angle_right_deg for p in planes])),
        spread_deg=float(all_angles.std(ddof=1)) if all_angles.size > 1 else 0.0,
        planes=planes,
        half_planes=half_planes,
        pile_height_m=float((z + rad).max()),
        depth_m=None if depth_m is None else float(depth_m),
        step_m=step,
        toe_fraction=toe_fraction,
        crest_fraction=crest_fraction,
        skipped=skipped,
    )

"""Elongated particles: clump templates of a chosen aspect ratio at constant solid volume.

Setting `aspect_ratio: {MATERIAL: A, ...}` (length / width, A >= 1) reshapes that material's
particles before the packing is generated:
  - a sphere material becomes a straight rod of n equal overlapping spheres (n = ceil(2(A-1)) + 1,
    spacing 2r(A-1)/(n-1) <= r, so the rod's outline stays smooth) with the volume of the sphere of
    mean volume of its radius range (the size spread is given up: one template per material),
  - a clump material (RHB's four-sphere husk) is stretched along its axis and its members'
    radii scaled together, keeping its volume, until its length/width is A.
Elongation is what makes straw and husk fragments interlock and stand steeper than spheres of
the same friction (Cleary & Sawley 2002, Appl. Math. Model. 26, 89; the multi-sphere method of
Favier et al. 1999, Eng. Comput. 16, 467, which YADE's clumps implement). Volume is kept so that
the mix by solid volume and the mass of the sample do not move with the shape.

Volumes are of the union of the members (overlaps counted once), exact for collinear members as a
solid of revolution. YADE side: the templates are ordinary clumps (`appendClumped` with
`discretization`, so YADE's mass matches this volume); contacts stay Hertz-Mindlin between member
spheres (adhesion and rolling resistance act per member contact, docs/physics.md).
"""
import math

import numpy as np

from . import Mechanism, register


def collinear_axis(template):
    """(axis unit vector, centre) of a template whose member centres lie on one line."""
    t = np.asarray(template, dtype=float)
    c = t[:, :3].mean(axis=0)
    if len(t) == 1:
        return np.array([1.0, 0.0, 0.0]), c
    _, _, vt = np.linalg.svd(t[:, :3] - c)
    axis = vt[0]
    off = (t[:, :3] - c) - np.outer((t[:, :3] - c) @ axis, axis)
    if np.max(np.linalg.norm(off, axis=1)) > 1e-9 * max(t[:, 3]):
        raise ValueError("particle_shape: clump members are not collinear")
    return axis, c


def union_volume(x, r, n=20001):
    """Volume of the union of spheres centred at x (on one axis) with radii r: the solid of
    revolution of max_i sqrt(r_i^2 - (s - x_i)^2), by Simpson's rule."""
    x, r = np.asarray(x, float), np.asarray(r, float)
    s = np.linspace((x - r).min(), (x + r).max(), n)
    rho2 = np.max(r[:, None] ** 2 - (s[None, :] - x[:, None]) ** 2, axis=0).clip(min=0.0)
    h = s[1] - s[0]
    w = np.ones(n)
    w[1:-1:2], w[2:-1:2] = 4.0, 2.0
    return float(math.pi * h / 3.0 * (w * rho2).sum())


def aspect_ratio(x, r):
    x, r = np.asarray(x, float), np.asarray(r, float)
    return float(((x + r).max() - (x - r).min()) / (2.0 * r.max()))


def rod_template(volume, ratio):
    """Rod of equal spheres along x with length/width `ratio` and union volume `volume`."""
    if ratio < 1.0:
        raise ValueError("particle_shape: aspect ratio must be >= 1")
    if ratio == 1.0:
        return np.array([[0.0, 0.0, 0.0, (3.0 * volume / (4.0 * math.pi)) ** (1.0 / 3.0)]])
    n = int(math.ceil(2.0 * (ratio - 1.0) - 1e-12)) + 1
    spacing = 2.0 * (ratio - 1.0) / (n - 1)              # at r = 1
    x = (np.arange(n) - (n - 1) / 2.0) * spacing
    r = (volume / union_volume(x, np.ones(n))) ** (1.0 / 3.0)
    return np.column_stack([x * r, np.zeros(n), np.zeros(n), np.full(n, r)])


def stretched_template(template, ratio):
    """The collinear clump `template` stretched along its axis (positions x q, radii x 1) to
    length/width `ratio`, then scaled as a whole back to its own volume."""
    t = np.asarray(template, dtype=float)
    axis, c = collinear_axis(t)
    x, r = (t[:, :3] - c) @ axis, t[:, 3]
    if ratio < aspect_ratio(0 * x, r):
        raise ValueError("particle_shape: aspect ratio below that of the template's widest member")
    lo, hi = 0.0, 1.0
    while aspect_ratio(x * hi, r) < ratio:                # the ratio grows with the stretch q
        hi *= 2.0
    for _ in range(100):
        q = 0.5 * (lo + hi)
        lo, hi = (q, hi) if aspect_ratio(x * q, r) < ratio else (lo, q)
    q = 0.5 * (lo + hi)
    k = (union_volume(x, r) / union_volume(x * q, r)) ** (1.0 / 3.0)
    xs, rs = x * q * k, r * k
    return np.column_stack([np.outer(xs, axis) , rs])


def mean_sphere_volume(rmin, rmax):
    if rmax > rmin:
        return math.pi / 3.0 * (rmax ** 4 - rmin ** 4) / (rmax - rmin)
    return 4.0 / 3.0 * math.pi * rmin ** 3


@register("particle_shape")
class ParticleShape(Mechanism):

    def shaped_particles(self, particles):
        """particles (params['particles']) with each listed material's template reshaped."""
        out = dict(particles)
        for name, ratio in sorted((self.settings.get("aspect_ratio") or {}).items()):
            if name not in particles:
                raise ValueError(f"particle_shape: no particle material {name!r}")
            p, ratio = particles[name], float(ratio)
            if p["shape"] == "sphere":
                t = rod_template(mean_sphere_volume(float(p["radius_min"]), float(p["radius_max"])), ratio)
            else:
                t = stretched_template(p["spheres"], ratio)
            if len(t) == 1:
                out[name] = {"shape": "sphere", "radius_min": float(t[0, 3]), "radius_max": float(t[0, 3])}
            else:
                out[name] = {"shape": "clump", "spheres": t.tolist()}
        return out

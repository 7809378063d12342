"""Particle generation without overlaps (pure numpy, no YADE): random sequential addition.

Each particle is a set of spheres (a free sphere, or the members of a rigid clump) placed at a
uniformly random position (and, for clumps, a uniformly random orientation) and kept only if it
overlaps nothing placed before. A seeded numpy Generator makes the packing a pure function of the
parameters and the seed. The loose packing this gives (solid fraction ~0.3) is then settled by
gravity in YADE, as a lab sample poured into a mould settles.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Particle:
    material: str
    spheres: np.ndarray          # (n, 4): x, y, z, r in the world frame
    is_clump: bool = False
    is_lump: bool = False        # spheres of an agglomerate (free bodies, bonded in YADE)


@dataclass
class Species:
    material: str
    kind: str                    # "sphere", "clump" or "lump" (agglomerate of `lump_size` spheres)
    radius_min: float = 0.0      # spheres and lump members: radius drawn uniformly from [min, max]
    radius_max: float = 0.0
    template: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))  # clumps: x, y, z, r
    lump_size: int = 0
    lump_overlap: float = 0.0    # lump members' overlap at construction, x their radii

    @property
    def key(self):
        """Its entry in a counts dict: the material, or MATERIAL@lump for its lumps."""
        return f"{self.material}@lump" if self.kind == "lump" else self.material

    def as_lumps(self, size, overlap):
        """The species of lumps of `size` spheres of this (sphere) species."""
        if self.kind != "sphere":
            raise ValueError(f"agglomerates: {self.material} is a clump; only sphere materials lump")
        return Species(self.material, "lump", self.radius_min, self.radius_max,
                       lump_size=int(size), lump_overlap=float(overlap))

    @classmethod
    def from_params(cls, material, p):
        if p["shape"] == "sphere":
            return cls(material, "sphere", float(p["radius_min"]), float(p["radius_max"]))
        return cls(material, "clump", template=np.asarray(p["spheres"], dtype=float))

    def mean_solid_volume(self):
        if self.kind in ("sphere", "lump"):
            a, b = self.radius_min, self.radius_max
            v = math.pi / 3 * (b ** 4 - a ** 4) / (b - a) if b > a else 4 / 3 * math.pi * a ** 3
            # a lump: its members' volumes (their construction overlaps, ~1e-3 r, neglected)
            return v * self.lump_size if self.kind == "lump" else v
        return clump_volume(self.template)

    def max_sphere_radius(self):
        return self.radius_max if self.kind != "clump" else float(self.template[:, 3].max())

    def max_extent(self):
        if self.kind == "sphere":
            return self.radius_max
        if self.kind == "lump":       # a bound (a straight chain): only orders the fill
            return self.radius_max * (2 * self.lump_size - 1)
        t = self.template
        return float(np.max(np.linalg.norm(t[:, :3], axis=1) + t[:, 3]))

    def draw(self, rng):
        """Body-frame spheres (n, 4) of one particle."""
        if self.kind == "sphere":
            r = rng.uniform(self.radius_min, self.radius_max) if self.radius_max > self.radius_min \
                else self.radius_min
            return np.array([[0.0, 0.0, 0.0, r]])
        if self.kind == "lump":       # a fresh random cluster each time: no orientation needed
            from .contact.agglomerates import lump_template
            radii = rng.uniform(self.radius_min, self.radius_max, size=self.lump_size)
            return lump_template(radii, rng, self.lump_overlap)[0]
        rot = random_rotation(rng)
        out = self.template.copy()
        out[:, :3] = out[:, :3] @ rot.T
        return out


def clump_volume(template, n=40):
    """Solid volume of a union of spheres (overlaps counted once), on an n^3 grid per axis."""
    t = np.asarray(template, dtype=float)
    lo = (t[:, :3] - t[:, 3:4]).min(axis=0)
    hi = (t[:, :3] + t[:, 3:4]).max(axis=0)
    axes = [np.linspace(lo[k], hi[k], n) for k in range(3)]
    g = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    inside = np.zeros(len(g), dtype=bool)
    for x, y, z, r in t:
        inside |= ((g - (x, y, z)) ** 2).sum(axis=1) <= r * r
    cell = np.prod([(hi[k] - lo[k]) / (n - 1) for k in range(3)])
    return float(inside.sum() * cell)


def random_rotation(rng):
    """Uniformly random rotation matrix (from a random unit quaternion)."""
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def species_counts(species, solid_volume, volume_ratio, basis="solid", packing_fraction=None):
    """How many particles of each species make `solid_volume` with the mix `volume_ratio`.

    basis 'solid': the ratio is of particle (solid) volumes. basis 'bulk': the ratio is of poured
    (bulk) volumes, as measured with a cup in the lab; each bulk volume holds packing_fraction[m]
    of solid, so the solid ratio is ratio[m] * packing_fraction[m].
    """
    weights = {}
    for s in species:
        w = float(volume_ratio[s.material])
        if basis == "bulk":
            w *= float(packing_fraction[s.material])
        weights[s.material] = w
    total = sum(weights.values())
    return {s.material: max(1, round(solid_volume * weights[s.material] / total / s.mean_solid_volume()))
            for s in species}


class _Grid:
    """Uniform hash grid of placed spheres for overlap queries."""

    def __init__(self, cell):
        self.cell = cell
        self.cells: dict[tuple, list] = {}

    def _key(self, p):
        return tuple(int(math.floor(c / self.cell)) for c in p)

    def overlaps(self, spheres):
        for x, y, z, r in spheres:
            kx, ky, kz = self._key((x, y, z))
            for i in (kx - 1, kx, kx + 1):
                for j in (ky - 1, ky, ky + 1):
                    for k in (kz - 1, kz, kz + 1):
                        for (a, b, c, s) in self.cells.get((i, j, k), ()):
                            if (a - x) ** 2 + (b - y) ** 2 + (c - z) ** 2 < (r + s) ** 2:
                                return True
        return False

    def add(self, spheres):
        for sph in spheres:
            self.cells.setdefault(self._key(sph[:3]), []).append(tuple(sph))


def _fill(rng, species, counts, random_centre, inside, region, max_attempts):
    """Random sequential addition shared by the moulds: largest particle first (a random
    permutation breaks ties evenly), each at a uniformly random position and orientation,
    redrawn until it lies inside the region and overlaps nothing placed. `random_centre(rng)`
    draws a position, `inside(world)` checks every member sphere (rows x, y, z, r)."""
    order = [s for s in species for _ in range(counts[s.key])]
    order = [order[i] for i in rng.permutation(len(order))]
    order.sort(key=lambda s: -s.max_extent())
    r_max_sphere = max(s.max_sphere_radius() for s in species)
    grid = _Grid(2 * r_max_sphere)
    placed = []
    for n, sp in enumerate(order):
        body = sp.draw(rng)
        for _ in range(max_attempts):
            world = body.copy()
            world[:, :3] += random_centre(rng)
            if inside(world) and not grid.overlaps(world):
                grid.add(world)
                placed.append(Particle(sp.material, world, is_clump=sp.kind == "clump",
                                       is_lump=sp.kind == "lump"))
                break
        else:
            raise ValueError(f"packing: could not place particle {n + 1} of {len(order)} "
                             f"({sp.material}) in the {region}; make the {region} taller")
    return placed


def fill_cylinder(rng, species, counts, radius, z_min, z_max, max_attempts=2000):
    """Place counts[material] particles of each species inside the cylinder r < radius,
    z_min < z < z_max. Raises ValueError when the region is too small for the particles."""
    def random_centre(rng):
        # uniform in the disc (sqrt for area)
        rho = radius * math.sqrt(rng.uniform())
        phi = rng.uniform(0, 2 * math.pi)
        return np.array([rho * math.cos(phi), rho * math.sin(phi), rng.uniform(z_min, z_max)])

    def inside(world):
        r = world[:, 3]
        return not (np.any(np.hypot(world[:, 0], world[:, 1]) + r > radius)
                    or np.any(world[:, 2] - r < z_min) or np.any(world[:, 2] + r > z_max))

    return _fill(rng, species, counts, random_centre, inside, "region", max_attempts)


def fill_cylinder_to_volume(seed, species, counts, radius, z_min, solid_fraction=0.3, max_tries=8):
    """fill_cylinder into a column whose height holds the particles at `solid_fraction`; on
    failure the column is made 15 % taller and filled again from the same seed (deterministic)."""
    solid = sum(counts[s.key] * s.mean_solid_volume() for s in species)
    phi = solid_fraction
    for _ in range(max_tries):
        height = solid / (math.pi * radius ** 2 * phi)
        try:
            return fill_cylinder(np.random.default_rng(seed), species, counts, radius,
                                 z_min, z_min + height), z_min + height
        except ValueError:
            phi /= 1.15
    raise ValueError("packing: particles do not fit in the cylinder even when loosely stacked")


def fill_box(rng, species, counts, half_x, half_y, z_min, z_max, max_attempts=2000):
    """Place counts[material] particles of each species inside the box |x| < half_x,
    |y| < half_y, z_min < z < z_max (a rectangular mould centred on the z axis). Same rules as
    fill_cylinder. Raises ValueError when the region is too small for the particles."""
    def random_centre(rng):
        return np.array([rng.uniform(-half_x, half_x), rng.uniform(-half_y, half_y),
                         rng.uniform(z_min, z_max)])

    def inside(world):
        r = world[:, 3]
        return not (np.any(np.abs(world[:, 0]) + r > half_x) or np.any(np.abs(world[:, 1]) + r > half_y)
                    or np.any(world[:, 2] - r < z_min) or np.any(world[:, 2] + r > z_max))

    return _fill(rng, species, counts, random_centre, inside, "box", max_attempts)


def fill_box_to_volume(seed, species, counts, half_x, half_y, z_min, solid_fraction=0.3, max_tries=8):
    """fill_box into a column whose height holds the particles at `solid_fraction`; on failure
    the column is made 15 % taller and filled again from the same seed (deterministic).
    Returns (particles, column top)."""
    solid = sum(counts[s.key] * s.mean_solid_volume() for s in species)
    phi = solid_fraction
    for _ in range(max_tries):
        height = solid / (4 * half_x * half_y * phi)
        try:
            return fill_box(np.random.default_rng(seed), species, counts, half_x, half_y,
                            z_min, z_min + height), z_min + height
        except ValueError:
            phi /= 1.15
    raise ValueError("packing: particles do not fit in the box even when loosely stacked")

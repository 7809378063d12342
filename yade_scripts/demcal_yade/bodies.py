"""Put generated particles into YADE and read the state back."""
import math


def add_particles(particles, material_ids, discretization, lumps=None):
    """Append spheres/clumps/lumps. `discretization` makes YADE integrate clump mass and inertia
    on a grid, so overlapping members are not counted twice (appendClumped sums them otherwise).
    Lumps go to `lumps` (the agglomerates mechanism: twin material, bonds); without it their
    members are plain free spheres. Returns, per particle, its sphere body ids (creation order)."""
    from yade import O, utils
    ids = []
    for p in particles:
        if p.is_lump and lumps is not None:
            ids.append(lumps.append_lump(p.spheres, p.material))
            continue
        mat = material_ids[p.material]
        spheres = [utils.sphere(tuple(map(float, s[:3])), float(s[3]), material=mat) for s in p.spheres]
        if p.is_clump:
            _, members = O.bodies.appendClumped(spheres, discretization=int(discretization))
            ids.append(list(members))
        else:
            ids.append([O.bodies.append(s) for s in spheres])
    return ids


def split_lumps(particles, ids):
    """Lump members as particles of their own (free spheres in YADE): (particles, ids)."""
    from .packing import Particle
    out_p, out_i = [], []
    for p, sids in zip(particles, ids):
        if p.is_lump:
            out_p += [Particle(p.material, p.spheres[k:k + 1]) for k in range(len(sids))]
            out_i += [[i] for i in sids]
        else:
            out_p.append(p)
            out_i.append(sids)
    return out_p, out_i


def sphere_rows(material_names):
    """(id, x, y, z, radius, material, clump_id) for every sphere; clump_id -1 for free spheres."""
    from yade import O, Sphere
    rows = []
    for b in O.bodies:
        if b is None or not isinstance(b.shape, Sphere):
            continue
        x, y, z = b.state.pos
        rows.append((b.id, float(x), float(y), float(z), float(b.shape.radius),
                     material_names[b.material.id], b.clumpId if b.isClumpMember else -1))
    return rows


PARTICLE_COLUMNS = ("id", "x", "y", "z", "radius", "material", "clump_id")


def extents(ids):
    """(x_min, y_min, z_min), (x_max, y_max, z_max) of the spheres `ids` (radii included)."""
    from yade import O
    lo = [math.inf] * 3
    hi = [-math.inf] * 3
    for i in ids:
        b = O.bodies[i]
        r = b.shape.radius
        for k in range(3):
            lo[k] = min(lo[k], b.state.pos[k] - r)
            hi[k] = max(hi[k], b.state.pos[k] + r)
    return lo, hi


def dynamic_bodies():
    """Free spheres and clumps (not clump members, not walls): the bodies Newton moves."""
    from yade import O
    return [b for b in O.bodies if b is not None and b.dynamic and not b.isClumpMember]

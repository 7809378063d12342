"""Lumps of pre-bonded particles in the poured sample (the paper's "lumps of the substrate").

Settings: `lump_size` (spheres per lump, >= 2), `lump_fraction` (share of the lumping materials'
particles that are in lumps, 0..1), `bond_strength` (N, tensile strength of one intra-lump bond),
`shear_ratio` (shear strength / tensile strength), `materials` (which particle materials lump;
default all particle materials).

A lump is built as a compact random cluster: each new member is placed touching (overlap
`bond_overlap` x its radius) a random member already placed, in a random direction, without
overlapping the others. Its members are ordinary spheres of a CohFrictMat twin of their material
(same E, nu, density; the Ip2 MatchMakers treat the twin as the material itself, see
ContactModel.alias_material), and only the member pairs that touch at construction are bonded:
  - bonds: Ip2_CohFrictMat_CohFrictMat_CohFrictPhys + Law2_ScGeom6D_CohFrictPhys_CohesionMoment
    (linear spring; a bond breaks when its tensile force exceeds `bond_strength` or its shear
    force exceeds shear_ratio x bond_strength; then it is a frictional contact until it opens),
  - bonding: `initCohesion` on exactly those pairs for one step, then each bond's
    normalAdhesion/shearAdhesion set to the strengths, then the CohFrict Ip2 is taken out of the
    dispatcher, so every later contact (between lumps, with free particles, a broken bond that
    closes again) is the calibrated Hertz-Mindlin contact,
  - CohFrict needs ScGeom6D geometry; Hertz-Mindlin runs on it unchanged.
The lump picture is that of wet-granulation agglomerates with solid or capillary bonds (Rumpf
1962; in DEM e.g. Thornton & Liu 2004, Powder Technol. 143, 110, bonded-sphere agglomerates).
"""
import math

import numpy as np

from . import Mechanism, register


def lump_template(radii, rng, overlap=1e-3, max_tries=2000):
    """(n, 4) member spheres (x, y, z, r) of one compact lump, centred on its centroid, and the
    list of member pairs (i, j) that touch (the bonds)."""
    radii = [float(r) for r in radii]
    pos = [np.zeros(3)]
    for k in range(1, len(radii)):
        rk = radii[k]
        for _ in range(max_tries):
            j = int(rng.integers(k))
            d = rng.normal(size=3)
            d /= np.linalg.norm(d)
            p = pos[j] + d * (radii[j] + rk) * (1.0 - overlap)
            if all(np.linalg.norm(p - pos[m]) >= (radii[m] + rk) * (1.0 - overlap) - 1e-15
                   for m in range(k) if m != j):
                pos.append(p)
                break
        else:
            raise RuntimeError("agglomerates: could not place a lump member")
    pos = np.array(pos)
    pos -= pos.mean(axis=0)
    spheres = np.column_stack([pos, radii])
    return spheres, touching_pairs(spheres)


def touching_pairs(spheres):
    """Member pairs (i, j) of a lump (rows x, y, z, r) that overlap: the pairs that are bonded."""
    s = np.asarray(spheres, dtype=float)
    return [(a, b) for a in range(len(s)) for b in range(a + 1, len(s))
            if np.linalg.norm(s[a, :3] - s[b, :3]) < s[a, 3] + s[b, 3]]


def lump_count(n_particles, lump_size, lump_fraction):
    """How many lumps of `lump_size` make `lump_fraction` of n_particles (rounded)."""
    return int(round(lump_fraction * n_particles / lump_size))


@register("agglomerates")
class Agglomerates(Mechanism):

    def __init__(self, model, settings):
        super().__init__(model, settings)
        self.size = int(settings["lump_size"])
        self.fraction = self.setting("lump_fraction")
        self.strength = self.setting("bond_strength")
        self.shear_ratio = self.setting("shear_ratio")
        self.overlap = self.setting("bond_overlap")
        if self.size < 2 or not 0.0 <= self.fraction <= 1.0:
            raise ValueError("agglomerates: need lump_size >= 2 and 0 <= lump_fraction <= 1")
        self.twin_ids = {}          # material name -> CohFrictMat id
        self.bond_pairs = []        # (id1, id2) of every intra-lump bond
        self.lumps = []             # body ids per lump
        self.cohesive_ip2 = None

    def lumping_materials(self, particles):
        """The materials that lump: `materials`, or every sphere-shaped particle material (a lump
        is made of spheres; a clump material listed explicitly is an error, see as_lumps)."""
        return self.settings.get("materials") or sorted(m for m, p in particles.items()
                                                        if p["shape"] == "sphere")

    def lumped_fill(self, species, counts):
        """The fill's species and counts with lumps: of each lumping material, lump_count lumps
        of `lump_size` spheres replace as many free spheres, their members drawn from the same
        radius range (the same solid volume, in expectation). Returns (species, counts) keyed by
        Species.key (MATERIAL@lump for the lumps)."""
        names = set(self.settings.get("materials") or [s.material for s in species if s.kind == "sphere"])
        out_species, out_counts = list(species), {s.key: counts[s.key] for s in species}
        for sp in species:
            if sp.material not in names:
                continue
            lumps = sp.as_lumps(self.size, self.overlap)
            n = lump_count(counts[sp.material], self.size, self.fraction)
            out_counts[sp.material] -= n * self.size
            out_counts[lumps.key] = n
            out_species.append(lumps)
        return out_species, out_counts

    def create_twin_materials(self, materials, names=None):
        """One CohFrictMat per lumping material; call before the engines are built."""
        from yade import O, CohFrictMat
        names = names or self.settings.get("materials") or [
            m for m in materials if m not in self.model.params["wall_materials"]]
        mu = float(self.model.pairs[self.model.default_pair]["static_friction"])
        for name in names:
            m = materials[name]
            mid = O.materials.append(CohFrictMat(
                young=float(m["young_modulus"]), poisson=float(m["poisson_ratio"]),
                density=float(m["density"]), frictionAngle=math.atan(mu), isCohesive=True,
                normalCohesion=1.0, shearCohesion=1.0, momentRotationLaw=False,
                label=f"{name}_lump"))
            self.model.alias_material(name, mid)
            self.twin_ids[name] = mid
        return self.twin_ids

    def add_lump(self, centre, radii, material, rng):
        """Append one lump's spheres at `centre`; returns their body ids."""
        template, _ = lump_template(radii, rng, self.overlap)
        world = template.copy()
        world[:, :3] += np.asarray(centre, dtype=float)
        return self.append_lump(world, material)

    def append_lump(self, spheres, material):
        """Append a lump placed by the packing (rows x, y, z, r in the world frame) as spheres of
        the material's twin; its overlapping member pairs are bonded by bond(). Its body ids."""
        from yade import O, utils
        ids = [O.bodies.append(utils.sphere(tuple(map(float, s[:3])), float(s[3]),
                                            material=self.twin_ids[material])) for s in spheres]
        self.lumps.append(ids)
        self.bond_pairs += [(ids[a], ids[b]) for a, b in touching_pairs(spheres)]
        return ids

    def summary(self):
        """Lumps and bonds now (result.json)."""
        intact = len(self.intact_bonds())
        return {"lumps_built": len(self.lumps), "lump_size": self.size,
                "lump_members": sum(len(ids) for ids in self.lumps),
                "bonds": len(self.bond_pairs), "bonds_intact": intact,
                "bonds_broken": len(self.bond_pairs) - intact, "bond_strength_N": self.strength}

    def install_functors(self, engines):
        """Add the bond Ip2/Law2 to the scene's InteractionLoop and switch spheres to ScGeom6D."""
        from yade import (Ig2_Sphere_Sphere_ScGeom6D, Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Law2_ScGeom6D_CohFrictPhys_CohesionMoment, InteractionLoop)
        loop = next(e for e in engines if isinstance(e, InteractionLoop))
        loop.geomDispatcher.functors = [Ig2_Sphere_Sphere_ScGeom6D() if type(f).__name__ == "Ig2_Sphere_Sphere_ScGeom"
                                        else f for f in loop.geomDispatcher.functors]
        self.cohesive_ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(label="demcalLumpIp2")
        loop.physDispatcher.functors = list(loop.physDispatcher.functors) + [self.cohesive_ip2]
        loop.lawDispatcher.functors = list(loop.lawDispatcher.functors) + [
            Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, label="demcalLumpLaw")]
        return loop

    def bond(self):
        """Bond the lumps' touching member pairs (the scene must have run one step, so those
        contacts exist); afterwards new contacts are Hertz-Mindlin. Returns the bond count."""
        from yade import O, InteractionLoop
        for a, b in self.bond_pairs:
            O.interactions[a, b].phys.initCohesion = True
        O.step()                                  # the Ip2 turns initCohesion into a bond
        for a, b in self.bond_pairs:
            i = O.interactions[a, b]
            ph = i.phys
            # rest state = the lump as built (stress-free): else the construction overlap is a
            # compressive preload that jolts the lump when it is released
            ph.unp = i.geom.penetrationDepth
            ph.normalAdhesion = self.strength
            ph.shearAdhesion = self.shear_ratio * self.strength
        for ids in self.lumps:                    # forget the kick of the bonding steps
            for b in ids:
                O.bodies[b].state.vel = (0, 0, 0)
                O.bodies[b].state.angVel = (0, 0, 0)
        loop = next(e for e in O.engines if isinstance(e, InteractionLoop))
        loop.physDispatcher.functors = [f for f in loop.physDispatcher.functors
                                        if getattr(f, "label", "") != "demcalLumpIp2"]
        return len(self.bond_pairs)

    def intact_bonds(self):
        from yade import O
        alive = []
        for a, b in self.bond_pairs:
            try:
                i = O.interactions[a, b]
            except (IndexError, KeyError, RuntimeError):
                continue
            if i.isReal and type(i.phys).__name__ == "CohFrictPhys" and not i.phys.cohesionBroken:
                alive.append((a, b))
        return alive


def lumped_counts(lumps, params, species, counts):
    """A script's fill with the mechanism (None: unchanged): twin materials made, species and
    counts with the lumps (Agglomerates.lumped_fill). Call before the engines are built."""
    if lumps is None:
        return species, counts
    lumps.create_twin_materials(params["materials"], lumps.lumping_materials(params["particles"]))
    return lumps.lumped_fill(species, counts)


def bond_lumps(lumps, log):
    """After the engines and dt are set: one step makes the lumps' member contacts, bond() turns
    them into bonds (None: nothing to do)."""
    if lumps is None:
        return
    from yade import O
    lumps.install_functors(O.engines)
    O.step()
    n = lumps.bond()
    log(f"agglomerates: {len(lumps.lumps)} lumps of {lumps.size}, {n} bonds of {lumps.strength:.3g} N")

"""Cohesive bonds formed by compaction (compressed substrate mat), breakable in tension and shear.

Wet straw/biochar substrate pressed into a mat stays whole after ejection: compaction forms bonds
at the contacts (entangled fibres, capillary bridges that the pressure spreads). The DEM has no
fibres, so the mat's cohesion is modelled by a breakable bond on every contact, with a strength
given by a documented rule:

    F_n,max = bond_factor * (1.5 pi gamma R*  +  force_factor * F_hold * force_scale)   [N]
    F_s,max = shear_ratio * F_n,max                                                      [N]

  1.5 pi gamma R*  the JKR pull-off force of the pair (gamma = the pair's surface energy)
  F_hold           the normal force the contact carried at the end of the hold (0 for a contact that
                   formed only after the hold)
  force_scale      lab pressure / simulated pressure: a profile that reduces the particle stiffness
                   presses at a reduced pressure (same p/E*, the same compaction strain), so the hold
                   force is brought back to lab scale before it sets a strength. The strengths are
                   therefore lab-scale forces whatever the profile.
  bond_factor, force_factor, shear_ratio   from config (`bending_test.bonds`)
  strength_scale   the mismatch diagnosis' knob: listed in `contact.mechanisms` as
                   {name: compaction_bonds, strength_scale: x}, it multiplies F_n,max and F_s,max
                   (default 1)

How it fits the contact layer: during filling, compression and hold the mat follows the
calibrated Hertz-Mindlin + JKR + rolling model; this mechanism adds nothing there (no Ip2/Law2
keyword, no override). YADE cannot change the law of a live interaction, so at the end of the hold
the script rebuilds the scene at the same positions (same body ids) with JCFpm materials
(`Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM`): every sphere pair in contact gets a bond,
and `install()` writes the rule's strengths into each bond's `FnMax`/`FsMax` and sets its rest
overlap: `plastic_fraction` of the end-of-hold overlap is permanent (compaction), the remainder is
elastic and springs back on unloading (see install()). Unloading, ejection and bending run with
the bonded law. A bond breaks when its stretch beyond the rest overlap exceeds F_n,max/kn or its
shear force exceeds F_s,max + F_n tan(phi); a broken bond keeps Coulomb friction with the pair's
static friction (tan(phi) of the default pair; walls/pins use the particle-steel pair). JCFpm's
normal spring is linear, kn = 2 E1 R1 E2 R2 / (E1 R1 + E2 R2), with the bonded scene's moduli; it
carries no bending moment and has no contact damping: the bonded phases use the Newton
integrator's local damping (`newton_damping` of the bending profile).
"""
import math

from . import Mechanism, register
from ..jkr import pull_off_force
from ..pairs import pair_key

PARTICLE_TYPE = 1   # JCFpm bonds only pairs of materials with equal `type`
WALL_TYPE = 0


@register("compaction_bonds")
class CompactionBonds(Mechanism):
    pair_fields = ("surface_energy", "static_friction")

    def _f(self, key, default=None):
        v = self.settings.get(key, default)
        if v is None:
            raise ValueError(f"compaction_bonds: setting {key!r} missing")
        return float(v)

    def strengths(self, pair, r_eff, f_hold, pull_off=None):
        """(F_n,max, F_s,max) in N of a bond of `pair` with effective radius r_eff (m) whose
        contact carried f_hold (N, simulated) at the end of the hold. pull_off: the contact's own
        pull-off force at the end of the hold when a mechanism changed it (consolidation_adhesion:
        A0 + min(c delta_max, cap)); else the pair's JKR pull-off."""
        if pull_off is None:
            pull_off = pull_off_force(float(self.model.pairs[pair]["surface_energy"]), r_eff)
        # strength_scale: the diagnosis candidate's own strength knob (docs/mechanisms.md),
        # a multiplier on the rule so that 1 is the calibrated mat
        fn = self._f("strength_scale", 1.0) * self._f("bond_factor") * (pull_off
                                       + self._f("force_factor") * max(f_hold, 0.0)
                                       * self._f("force_scale", 1.0))
        return fn, self._f("shear_ratio") * fn

    # --- the bonded scene -------------------------------------------------------------------
    def create_materials(self, materials, wall_materials):
        """JCFpmMat per material (same E, nu, density); returns {name: id}. Strength values of the
        materials are placeholders (1 Pa): each bond gets its own strength in install()."""
        from yade import O, JCFpmMat
        default = self.model.default_pair
        particle_mat = default.split("-")[0]
        ids = {}
        for name in sorted(materials):
            m = materials[name]
            if name in wall_materials:
                mu = float(self.model.pairs[pair_key(particle_mat, name)]["static_friction"])
                typ, strength = WALL_TYPE, 0.0
            else:
                mu = float(self.model.pairs[default]["static_friction"])
                typ, strength = PARTICLE_TYPE, 1.0
            ids[name] = O.materials.append(JCFpmMat(
                young=float(m["young_modulus"]), poisson=float(m["poisson_ratio"]),
                density=float(m["density"]), frictionAngle=math.atan(mu), type=typ,
                tensileStrength=strength, cohesion=strength, label=f"{name}_bonded"))
        return ids

    def functors(self, bond_until_iter):
        """Ip2 (contacts that exist before iteration `bond_until_iter` become bonds) and Law2."""
        from yade import Ip2_JCFpmMat_JCFpmMat_JCFpmPhys, Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM
        return (Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=int(bond_until_iter)),
                Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(neverErase=False))

    def install(self, hold_forces, material_names, pull_offs=None):
        """Set each bond's strengths from the rule and its rest overlap. hold_forces:
        {(id1, id2): F_n at end of hold}; pull_offs: {(id1, id2): the contact's pull-off then} when
        a mechanism tracks it per contact. Returns the list of bonds (id1, id2, F_n,max, F_s,max).

        Rest overlap: JCFpm makes a new contact stress-free (rest overlap = current overlap). A bond
        keeps `plastic_fraction` of its overlap at the end of the hold as permanent (the plastic
        part of the compaction) and pushes back on the rest: 1 = fully plastic compaction, no
        springback; 0 = fully elastic, the bond's rest state is bare touching. Contacts with the mould
        walls are not bonds but follow the same rule (the mat is pressed into shape against them
        too): a linear JCFpm spring at its whole Hertz overlap would store several times the
        Hertz energy and burst the packing when the scene is rebuilt. When the bonded scene uses
        stiffer particles than the compaction (bonded_stiffness_reduction < stiffness_reduction),
        the elastic remainder is scaled by E_compaction / E_bonded (`elastic_overlap_scale`), so
        each contact carries the same elastic force as with the compaction stiffness."""
        from yade import O
        from . import contact_radii
        beta = self._f("plastic_fraction", 1.0)
        # elastic remainder of the overlap, in the bonded scene's stiffness (same force)
        elastic = (1.0 - beta) * self._f("elastic_overlap_scale", 1.0)
        bonds = []
        for i in O.interactions:
            if not i.isReal:
                continue
            i.phys.initD = (1.0 - elastic) * max(float(i.geom.penetrationDepth), 0.0)
            if not i.phys.isCohesive:
                continue
            b1, b2 = O.bodies[i.id1], O.bodies[i.id2]
            pair = pair_key(material_names[b1.material.id], material_names[b2.material.id])
            r_eff, _ = contact_radii(i, O.bodies)
            key = (min(i.id1, i.id2), max(i.id1, i.id2))
            fn, fs = self.strengths(pair, r_eff, hold_forces.get(key, 0.0),
                                    None if pull_offs is None else pull_offs.get(key))
            i.phys.FnMax = fn
            i.phys.FsMax = fs
            bonds.append((key[0], key[1], fn, fs))
        return bonds


# --- helpers of a script that bonds a compacted packing ---------------------------------------
def contact_normal_forces(sphere_ids):
    """{(id1, id2): |F_n|} of the real contacts between the spheres `sphere_ids` (id1 < id2): the
    hold forces that install() turns into bond strengths."""
    from yade import O
    spheres = set(sphere_ids)
    forces = {}
    for i in O.interactions:
        if i.isReal and i.id1 in spheres and i.id2 in spheres:
            forces[(min(i.id1, i.id2), max(i.id1, i.id2))] = float(i.phys.normalForce.norm())
    return forces


def reach_functors(reach):
    """Sphere Bo1 and Ig2 of the bonded scene. reach > 1: pairs closer than reach x their touching
    distance are detected, hence bonded, at the first step; `stop_reach` then detects touching only."""
    from yade import Bo1_Sphere_Aabb, Ig2_Sphere_Sphere_ScGeom
    if reach > 1:
        return (Bo1_Sphere_Aabb(aabbEnlargeFactor=reach),
                Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=reach))
    return Bo1_Sphere_Aabb(), Ig2_Sphere_Sphere_ScGeom()


def stop_reach(bo1, ig2, reach):
    """After the bonding step: new contacts (broken pieces meeting again) form on touching only."""
    if reach > 1:
        bo1.aabbEnlargeFactor = -1
        ig2.interactionDetectionFactor = -1


def intact_bonds(bond_keys):
    """The (id1, id2) of `bond_keys` whose interaction is still real and cohesive."""
    from yade import O
    alive = []
    for a, b in bond_keys:
        try:
            i = O.interactions[a, b]
        except (IndexError, KeyError, RuntimeError):
            continue
        if i.isReal and i.phys.isCohesive:
            alive.append((a, b))
    return alive

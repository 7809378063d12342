"""Adhesion that grows with the contact's largest past overlap (consolidation), Hertz kept.

Pull-off force of a contact:  F_po = A0 + min(c * delta_max, cap)

  A0         the pair's JKR pull-off 1.5 pi gamma R* when `jkr_adhesion` is on, else 0
  delta_max  the largest overlap this contact has reached (a re-formed contact starts afresh)
  c          `growth` (N/m, simulated scale: the venv converts it, see docs/mechanisms.md)
  cap        `cap` (N): the extra adhesion saturates, as the Luding model's does

This is the behaviour of the elasto-plastic adhesive models of Luding (2008, Granular Matter 10,
235: pull-off kc k2 delta0/(k2 + kc) with delta0 growing with delta_max) and of EEPA (Thakur et
al. 2014, Granular Matter 16, 383: pull-off grows with the plastic overlap), linear in delta_max
and saturating, but on the calibrated Hertz-Mindlin loading curve. YADE's own Luding law
(LudingMat) is linear, has no rolling resistance and needs LudingMat walls, so instead one PyRunner
tracks delta_max per contact and writes it into the Mindlin law's constant `adhesionForce` (which
the law subtracts while the spheres overlap). It runs after the pair updater's first write, every
`period` steps (a lag of at most `period` steps in the adhesion).
"""
from . import Mechanism, register, contact_radii
from ..jkr import pull_off_force
from ..pairs import pair_key


@register("consolidation_adhesion")
class ConsolidationAdhesion(Mechanism):
    pair_fields = ("surface_energy",)

    def __init__(self, model, settings):
        super().__init__(model, settings)
        self.growth = self.setting("growth")
        self.cap = self.setting("cap")
        self.period = int(settings.get("period", 1))
        self.state = {}      # (id1, id2) -> [iterMadeReal, delta_max, A0]
        self.base_cache = {}

    def law_kwargs(self):
        return {"includeAdhesion": True}

    def base_pull_off(self, i):
        """A0 of interaction i: the JKR pull-off of its pair when jkr_adhesion is on."""
        if self.model.mechanism("jkr_adhesion") is None:
            return 0.0
        from yade import O
        key = (i.id1, i.id2)
        a0 = self.base_cache.get(key)
        if a0 is None:
            names = self.model.material_names
            pair = pair_key(names[O.bodies[i.id1].material.id], names[O.bodies[i.id2].material.id])
            r_eff, _ = contact_radii(i, O.bodies)
            a0 = self.base_cache[key] = pull_off_force(float(self.model.pairs[pair]["surface_energy"]), r_eff)
        return a0

    def engines(self):
        import __main__
        from yade import PyRunner
        __main__._demcal_consolidation = self.step
        return [PyRunner(command="_demcal_consolidation()", iterPeriod=self.period, label="demcalConsolidation")]

    def pull_offs(self):
        """{(id1, id2), id1 < id2: A0 + min(c delta_max, cap)} of the contacts tracked now: what the
        mat test's compaction bonds take as each contact's adhesion at the end of the hold, so the
        cohesion that consolidation built carries into the bonded mat."""
        return {(min(a, b), max(a, b)): s[2] + min(self.growth * s[1], self.cap)
                for (a, b), s in self.state.items()}

    def step(self):
        from yade import O
        state, growth, cap = self.state, self.growth, self.cap
        seen = {}
        for i in O.interactions:
            if not i.isReal:
                continue
            key = (i.id1, i.id2)
            d = i.geom.penetrationDepth
            s = state.get(key)
            if s is None or s[0] != i.iterMadeReal:      # a new contact: no past compression yet
                s = [i.iterMadeReal, 0.0, self.base_pull_off(i)]
            if d > s[1]:
                s[1] = d
            i.phys.adhesionForce = s[2] + min(growth * s[1], cap)
            seen[key] = s
        self.state = seen    # contacts that ended are forgotten

"""JKR cohesion with the JKR pull-off force, per material pair.

YADE 2023.02 has no JKR law. Its Mindlin law (`includeAdhesion=True`) subtracts a constant
`adhesionForce` from the Hertz force while the spheres overlap. We set that force per interaction
to the JKR pull-off force 1.5*pi*gamma*R* of the pair (yade_scripts/demcal_yade/jkr.py), so the
force needed to pull a contact apart is JKR's exactly. What this approximation leaves out, measured
by tests/physics/test_contacts.py against the closed-form JKR curve and stated in docs/physics.md: the
JKR neck (attraction at negative overlap until the critical separation) and the overlap
dependence of the attraction.

YADE's own Ip2 sets adhesionForce = 4*pi*gamma_ip2*R*, so the Ip2 scalar is gamma_default*3/8:
the default pair is exact from the first step, the others are set by the pair updater.
"""
import math

from . import Mechanism, register
from ..jkr import pull_off_force


@register("jkr_adhesion")
class JKRAdhesion(Mechanism):
    pair_fields = ("surface_energy",)

    def ip2_kwargs(self):
        gamma = float(self.model.pairs[self.model.default_pair]["surface_energy"])
        return {"gamma": gamma * 1.5 / 4.0}

    def law_kwargs(self):
        return {"includeAdhesion": True}

    def interaction_overrides(self, pair, r_eff, r_roll):
        gamma = float(self.model.pairs[pair]["surface_energy"])
        return {"adhesionForce": pull_off_force(gamma, r_eff)}

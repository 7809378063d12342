"""Rolling friction of EDEM's constant-torque type (CDT), per material pair.

With `includeMoment=True` YADE's Mindlin law carries an elastic-plastic rolling spring: stiffness
`kr`, plastic limit |M| <= maxBendPl * |Fn|. With maxBendPl = mu_r * lever (lever = particle radius
for equal spheres and sphere-wall contacts) a rolling contact resists with M = mu_r * Fn * R, which
is EDEM's constant torque. The Ip2 sets maxBendPl = eta * Rmean, so eta = mu_r of the default pair;
other pairs get maxBendPl from the pair updater.

The spring stiffness follows Ai et al. (2011), kr = 2.25 * kn * mu_r^2 * R*^2, with kn the Hertz
tangent stiffness at a reference radius and overlap (`reference_radius`,
`reference_effective_modulus`, `rolling_reference_overlap` x R*, default 1 %) and mu_r of the
pair itself (Ip2's scalar krot for the default pair, the pair updater for the others). Only the
pre-rolling (elastic) stage depends on it; the rolling (plastic) torque does not.
"""
import math

from . import Mechanism, register


@register("rolling_constant_torque")
class ConstantTorqueRolling(Mechanism):
    pair_fields = ("rolling_friction",)

    def ip2_kwargs(self):
        mu_r = float(self.model.pairs[self.model.default_pair]["rolling_friction"])
        return {"eta": mu_r, "krot": self.rolling_stiffness(mu_r)}

    def law_kwargs(self):
        return {"includeMoment": True}

    def rolling_stiffness(self, mu_r):
        s = self.settings
        r_ref = float(s["reference_radius"])          # m, mean radius of the default pair
        e_eff = float(s["reference_effective_modulus"])  # Pa
        r_eff = r_ref / 2
        overlap = float(s.get("rolling_reference_overlap", 0.01)) * r_eff
        kn = 2.0 * e_eff * math.sqrt(r_eff * overlap)   # Hertz tangent stiffness dF/dd
        return 2.25 * kn * mu_r ** 2 * r_eff ** 2

    def interaction_overrides(self, pair, r_eff, r_roll):
        mu_r = float(self.model.pairs[pair]["rolling_friction"])
        # kr from the pair's own mu_r, so no pair's stiffness depends on another pair's factor
        return {"maxBendPl": mu_r * r_roll, "kr": self.rolling_stiffness(mu_r)}

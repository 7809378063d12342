"""Hertz-Mindlin (no slip) with restitution and static friction per material pair.

YADE's `Ip2_FrictMat_FrictMat_MindlinPhys` takes `en`, `es` and `frictAngle` as MatchMakers keyed
by material id, so these are exact for every pair from the moment a contact forms. The tangential
restitution equals the normal one, as in EDEM's Hertz-Mindlin (one damping ratio from e).
"""
import math

from . import Mechanism, register


@register("hertz_mindlin")
class HertzMindlin(Mechanism):
    pair_fields = ("restitution", "static_friction")

    def ip2_kwargs(self):
        en = self.model.match_maker("restitution")
        return {
            "en": en,
            "es": self.model.match_maker("restitution"),
            "frictAngle": self.model.match_maker("static_friction", lambda mu: math.atan(float(mu))),
        }

    def law_kwargs(self):
        return {"neverErase": False}

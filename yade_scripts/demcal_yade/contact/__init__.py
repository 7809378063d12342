"""The contact-model layer: Hertz-Mindlin in YADE plus switchable mechanisms.

A mechanism is one module here that subclasses `Mechanism` and registers itself with
`@register("name")`; a study switches it on by listing its name (and settings) in
`contact_model.mechanisms` of the parameter JSON. Each mechanism may
  - add keyword arguments to the Ip2 functor / Law2 functor (`ip2_kwargs`, `law_kwargs`),
  - ask for per-interaction overrides of contact properties that YADE's Ip2 cannot set per
    material pair (`interaction_overrides`, applied by one shared updater, see below),
  - add engines (`engines`, run after the integrator), e.g. a bonding step or an updater,
  - add force engines (`force_engines`), run between InteractionLoop and NewtonIntegrator: a force
    added with O.forces.addF after the integrator is reset before it acts, so a mechanism that
    adds forces of its own (capillary bridges) must sit there.
Adding a mechanism is one module plus config: nothing else in the scripts changes.

Why a per-interaction updater: `Ip2_FrictMat_FrictMat_MindlinPhys` takes `en`, `es` and
`frictAngle` per material pair (MatchMaker) but `gamma` and `eta` only as one scalar. The Ip2
scalars are set so that the most common pair (`default_pair`, RRS-RRS in the paper's mix) is exact
from the first step; every interaction of a body whose material is not in that pair (RHB clump
members, steel walls) is overwritten by `PairUpdater` every `pair_update_period` steps. Only the
new interactions of those bodies are written, so the cost stays small (see benchmarks/).
"""
from __future__ import annotations

import importlib

from ..pairs import pair_key

_REGISTRY: dict[str, type] = {}


def register(name):
    def deco(cls):
        cls.name = name
        _REGISTRY[name] = cls
        return cls
    return deco


def available():
    _load_all()
    return sorted(_REGISTRY)


def _load_all():
    for mod in ("hertz_mindlin", "jkr_adhesion", "rolling_constant_torque", "compaction_bonds",
                # candidate mechanisms of the mismatch diagnosis (docs/mechanisms.md)
                "capillary_bridges", "consolidation_adhesion", "hold_relaxation",
                "particle_shape", "agglomerates"):
        importlib.import_module(f"{__name__}.{mod}")


class Mechanism:
    """Base class: every hook is optional."""

    name = "?"
    # the pair fields (keys of params['pairs'][pair]) this mechanism reads
    pair_fields: tuple = ()

    def __init__(self, model: "ContactModel", settings: dict):
        self.model = model
        self.settings = settings

    def ip2_kwargs(self) -> dict:
        return {}

    def law_kwargs(self) -> dict:
        return {}

    def interaction_overrides(self, pair: str, r_eff: float, r_roll: float) -> dict:
        """Attributes of MindlinPhys to set on an interaction of `pair`."""
        return {}

    def engines(self) -> list:
        return []

    def force_engines(self) -> list:
        """Engines placed between InteractionLoop and NewtonIntegrator."""
        return []

    def setting(self, key, default=None):
        """A float setting; a missing one without default is an error naming the mechanism."""
        v = self.settings.get(key, default)
        if v is None:
            raise ValueError(f"{self.name}: setting {key!r} missing")
        return float(v)


class ContactModel:
    """Builds the YADE functors for a parameter set and keeps pair properties exact."""

    def __init__(self, params: dict, material_ids: dict, wall_materials=("steel",)):
        _load_all()
        self.params = params
        self.pairs = params["pairs"]
        self.material_ids = material_ids                    # name -> O.materials id
        self.material_names = {v: k for k, v in material_ids.items()}
        cm = params["contact_model"]
        self.default_pair = cm.get("default_pair") or next(iter(sorted(self.pairs)))
        self.update_period = int(cm["pair_update_period"])
        self.mechanisms = []
        for entry in cm["mechanisms"]:
            name, settings = (entry, {}) if isinstance(entry, str) else (entry["name"], entry)
            if name not in _REGISTRY:
                raise ValueError(f"contact_model.mechanisms: unknown mechanism {name!r}; "
                                 f"available: {sorted(_REGISTRY)}")
            self.mechanisms.append(_REGISTRY[name](self, settings))
        self._non_default_materials = set(material_ids) - set(self.default_pair.split("-"))
        self.updater = None

    # --- functors -------------------------------------------------------------------------
    def ip2(self):
        from yade import Ip2_FrictMat_FrictMat_MindlinPhys
        kw = {}
        for m in self.mechanisms:
            kw.update(m.ip2_kwargs())
        return Ip2_FrictMat_FrictMat_MindlinPhys(**kw)

    def law(self):
        from yade import Law2_ScGeom_MindlinPhys_Mindlin
        kw = {}
        for m in self.mechanisms:
            kw.update(m.law_kwargs())
        return Law2_ScGeom_MindlinPhys_Mindlin(**kw)

    def match_maker(self, field, transform=float):
        """MatchMaker keyed by material id for one pair field. Unmatched pairs never occur
        (pairs were checked up front), so algo='val' just avoids YADE's abort on 'avg'.
        Aliases (another YADE material standing for a named one, e.g. the CohFrictMat of
        agglomerate members) get their name's values."""
        from yade import MatchMaker
        ids_of = {}
        for mid, name in self.material_names.items():
            ids_of.setdefault(name, []).append(mid)
        matches = []
        for key, values in self.pairs.items():
            a, b = key.split("-")
            for ia in ids_of.get(a, ()):
                for ib in ids_of.get(b, ()):
                    matches.append((ia, ib, transform(values[field])))
        return MatchMaker(matches=matches, algo="val", val=float("nan"))

    def alias_material(self, name, material_id):
        """Let YADE material `material_id` stand for the named material `name` (same pairs).
        Call before the engines are built: the Ip2 MatchMakers are made from these ids."""
        self.material_names[int(material_id)] = name

    def engines(self, bodies_to_watch):
        """Extra engines: each mechanism's, then the shared per-interaction updater."""
        out = []
        for m in self.mechanisms:
            out.extend(m.engines())
        if any(type(m).interaction_overrides is not Mechanism.interaction_overrides
               for m in self.mechanisms):
            self.updater = PairUpdater(self, bodies_to_watch)
            out.append(self.updater.engine())
        return out

    def force_engines(self):
        out = []
        for m in self.mechanisms:
            out.extend(m.force_engines())
        return out

    def bodies_needing_update(self, bodies):
        """Ids of bodies whose material is outside the default pair (clumps themselves excluded)."""
        return [b.id for b in bodies
                if not b.isClump and self.material_names.get(b.material.id) in self._non_default_materials]

    def mechanism(self, name):
        """The active mechanism registered as `name`, or None."""
        for m in self.mechanisms:
            if m.name == name:
                return m
        return None

    def overrides_for(self, pair, r_eff, r_roll):
        out = {}
        for m in self.mechanisms:
            out.update(m.interaction_overrides(pair, r_eff, r_roll))
        return out


def contact_radii(interaction, bodies):
    """(R* for adhesion, lever arm for rolling) of one interaction.

    Sphere-sphere: R* = r1 r2/(r1+r2), lever = (r1+r2)/2 (YADE's Rmean; = r for equal spheres).
    Sphere-wall/facet: the wall is a flat plane, so R* = r and lever = r (YADE's own Ip2 would
    treat a wall as a sphere of equal radius and a facet as one of radius 2r).
    """
    r1 = r2 = None
    b1, b2 = bodies[interaction.id1], bodies[interaction.id2]
    if hasattr(b1.shape, "radius") and type(b1.shape).__name__ == "Sphere":
        r1 = b1.shape.radius
    if hasattr(b2.shape, "radius") and type(b2.shape).__name__ == "Sphere":
        r2 = b2.shape.radius
    if r1 and r2:
        return r1 * r2 / (r1 + r2), 0.5 * (r1 + r2)
    r = r1 or r2
    return r, r


class PairUpdater:
    """Sets per-pair properties on the new interactions of the watched bodies every N steps.

    Only interactions made real since the previous pass are touched: YADE's Ip2 sets these fields
    once, when a contact's phys is created, and the Mindlin law only reads them, so an interaction
    updated once stays right until it is erased (a re-formed contact is a new phys with a new
    `iterMadeReal`). Reading one attribute per old contact instead of comparing every field keeps
    the Python cost of a pass small (benchmarks/repose_throughput.py prints its share)."""

    def __init__(self, model: ContactModel, body_ids):
        self.model = model
        self.body_ids = list(body_ids)
        self.cache = {}
        self.by_ids = {}
        self.last_pass = -1   # O.iter of the previous pass; -1: visit every interaction

    def engine(self):
        import __main__
        from yade import PyRunner
        __main__._demcal_pair_update = self.apply
        # first run at step 0 too, so contacts present at start are right
        return PyRunner(command="_demcal_pair_update()", iterPeriod=self.model.update_period,
                        initRun=True, label="demcalPairUpdater")

    def reset(self):
        """Visit every interaction at the next pass: call after O.loadTmp() or
        O.interactions.clear(), when iteration numbers repeat and contacts are re-created."""
        self.last_pass = -1

    def apply(self):
        from yade import O
        now = O.iter
        if now < self.last_pass:   # the clock went back (a state was reloaded): start afresh
            self.last_pass = -1
        since = self.last_pass
        bodies = O.bodies
        names = self.model.material_names
        by_ids = self.by_ids
        with_body = O.interactions.withBody          # real interactions only
        for bid in self.body_ids:
            # the filter is all most passes do: a comprehension keeps it out of the loop body
            for i in [i for i in with_body(bid) if i.iterMadeReal > since]:
                key = (i.id1, i.id2)
                attrs = by_ids.get(key)
                if attrs is None:
                    # bodies keep their material and radius, so the overrides of an id pair are
                    # computed once; only a contact's phys is new each time it re-forms
                    m1 = names[bodies[i.id1].material.id]
                    m2 = names[bodies[i.id2].material.id]
                    r_eff, r_roll = contact_radii(i, bodies)
                    ck = (pair_key(m1, m2), r_eff, r_roll)
                    attrs = self.cache.get(ck)
                    if attrs is None:
                        attrs = self.cache[ck] = list(self.model.overrides_for(ck[0], r_eff, r_roll).items())
                    by_ids[key] = attrs
                phys = i.phys
                for k, v in attrs:
                    setattr(phys, k, v)
        self.last_pass = now

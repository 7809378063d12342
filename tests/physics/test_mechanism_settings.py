"""The candidate mechanisms' config side, no YADE: schema (on only when listed, defaults, ranges,
typos refused), the profile scaling of their values, compaction_bonds' own strength knob, and the
constant-volume shape templates."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from demcal.config import load_config, validate_config
from demcal.errors import UserError
from demcal.sim.bending_params import bending_params
from demcal.sim.scaling import mechanism_entry, resolved_profile, scaled_model

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "yade_scripts"))
from demcal_yade.contact import available  # noqa: E402
from demcal_yade.contact import particle_shape as ps  # noqa: E402

CANDIDATES = ["capillary_bridges", "consolidation_adhesion", "compaction_bonds", "hold_relaxation",
              "particle_shape", "agglomerates"]


def with_mechanisms(*extra):
    cfg = load_config()
    cfg["contact"]["mechanisms"] = list(cfg["contact"]["mechanisms"]) + list(extra)
    return validate_config(cfg)


def test_every_candidate_is_registered_and_off_by_default():
    assert set(CANDIDATES) <= set(available())
    names = [m if isinstance(m, str) else m["name"] for m in load_config()["contact"]["mechanisms"]]
    assert not set(names) & set(CANDIDATES)


@pytest.mark.parametrize("name", CANDIDATES)
def test_a_candidate_listed_by_name_gets_its_schema_defaults(name):
    cfg = with_mechanisms(name)
    entry = mechanism_entry(name, 1.0, 1.0)
    assert entry["name"] == name
    p = scaled_model(cfg, resolved_profile(cfg, "paper"), "paper", 0, {})
    assert p["contact_model"]["mechanisms"][-1] == entry


@pytest.mark.parametrize("bad", [{"name": "capillary_bridges", "moisture_content": 1.5},
                                 {"name": "capillary_bridges", "law": "lambert"},
                                 {"name": "hold_relaxation", "alpha": 1.0},
                                 {"name": "hold_relaxation", "tua": 10.0},
                                 {"name": "agglomerates", "lump_size": 1},
                                 {"name": "particle_shape", "aspect_ratio": {"RRS": 0.5}},
                                 {"name": "compaction_bonds", "strength_scale": 0}])
def test_bad_settings_are_refused(bad):
    with pytest.raises(UserError, match="contact.mechanisms"):
        with_mechanisms(bad)


def test_lab_values_scale_with_the_profile_by_the_documented_rules():
    s, k = 0.8, 100.0
    cap = mechanism_entry({"name": "capillary_bridges", "bridge_volume": 1e-10}, s, k)
    assert cap["surface_tension"] == pytest.approx(0.072 * s ** 2)     # Bond number kept
    assert cap["bridge_volume"] == pytest.approx(1e-10 * s ** 3)
    con = mechanism_entry({"name": "consolidation_adhesion", "growth": 10.0, "cap": 0.01}, s, k)
    assert con["growth"] == pytest.approx(10.0 * s ** (4 / 3) * k ** (-2 / 3))
    assert con["cap"] == pytest.approx(0.01 * s ** 3)
    # growth x overlap keeps its ratio to the weight: Hertz overlap at a force F ~ s^3
    delta = lambda f, r, e: (3 * f / (4 * e * math.sqrt(r))) ** (2 / 3)
    lab = 10.0 * delta(1e-3, 1e-3, 1e7) / 1e-3
    sim = con["growth"] * delta(1e-3 * s ** 3, 1e-3 * s, 1e7 / k) / (1e-3 * s ** 3)
    assert sim == pytest.approx(lab)
    agg = mechanism_entry({"name": "agglomerates", "bond_strength": 0.02}, s, k)
    assert agg["bond_strength"] == pytest.approx(0.02 * s ** 3)
    hold = mechanism_entry({"name": "hold_relaxation", "alpha": 0.2, "tau": 5.0}, s, k)
    assert (hold["alpha"], hold["tau"]) == (0.2, 5.0)


def test_compaction_bonds_candidate_carries_its_strength_scale_into_the_mat_test():
    cfg = with_mechanisms({"name": "compaction_bonds", "strength_scale": 2.5})
    profile = sorted(cfg["bending_profiles"])[0]
    p = bending_params(cfg, profile, 1)
    bonds = [m for m in p["contact_model"]["mechanisms"] if m["name"] == "compaction_bonds"]
    assert len(bonds) == 1 and bonds[0]["strength_scale"] == 2.5
    base = bending_params(load_config(), profile, 1)
    assert [m for m in base["contact_model"]["mechanisms"] if m["name"] == "compaction_bonds"][0]["strength_scale"] == 1.0

    from demcal_yade.contact import ContactModel
    from demcal_yade.contact.compaction_bonds import CompactionBonds

    class Model:
        pairs = p["pairs"]
    one = CompactionBonds(Model, dict(bonds[0], strength_scale=1.0)).strengths("RRS-RRS", 1e-3, 0.1)
    two = CompactionBonds(Model, bonds[0]).strengths("RRS-RRS", 1e-3, 0.1)
    assert two[0] == pytest.approx(2.5 * one[0]) and two[1] == pytest.approx(2.5 * one[1])
    assert ContactModel   # the layer imports without YADE


@pytest.mark.parametrize("ratio", [1.0, 1.25, 1.5, 2.0, 2.6, 3.0])
def test_rod_templates_keep_the_sphere_volume_at_any_aspect_ratio(ratio):
    v = 4 / 3 * math.pi * 2.5e-3 ** 3
    t = ps.rod_template(v, ratio)
    assert ps.union_volume(t[:, 0], t[:, 3]) == pytest.approx(v, rel=1e-9)
    assert ps.aspect_ratio(t[:, 0], t[:, 3]) == pytest.approx(ratio, rel=1e-12)
    if len(t) > 1:     # neighbours overlap by at least a radius: a smooth rod, no beads
        assert t[1, 0] - t[0, 0] <= t[0, 3] * (1 + 1e-12)


def test_union_volume_matches_the_grid_volume_of_the_packing():
    from demcal_yade.packing import clump_volume
    rhb = np.array([[-3e-3, 0, 0, 1.8e-3], [-1e-3, 0, 0, 2e-3], [1e-3, 0, 0, 2e-3], [3e-3, 0, 0, 1.8e-3]])
    assert ps.union_volume(rhb[:, 0], rhb[:, 3]) == pytest.approx(clump_volume(rhb, n=120), rel=2e-3)
    t = ps.stretched_template(rhb, 3.0)
    assert ps.union_volume(t[:, 0], t[:, 3]) == pytest.approx(ps.union_volume(rhb[:, 0], rhb[:, 3]), rel=1e-9)
    assert ps.aspect_ratio(t[:, 0], t[:, 3]) == pytest.approx(3.0, rel=1e-9)


# --- the mechanisms in the real tests' scenes, their pure-Python side ---------------------------
def _mix_species():
    from demcal_yade.packing import Species
    husk = np.array([[-3e-3, 0, 0, 1.8e-3], [-1e-3, 0, 0, 2e-3], [1e-3, 0, 0, 2e-3], [3e-3, 0, 0, 1.8e-3]])
    return [Species("RHB", "clump", template=husk), Species("RRS", "sphere", 2e-3, 3e-3)]


def _agglomerates(**settings):
    from demcal_yade.contact.agglomerates import Agglomerates
    entry = mechanism_entry({"name": "agglomerates", **settings}, 1.0, 1.0)
    return Agglomerates(model=None, settings=entry)


def test_lumps_replace_their_share_of_free_spheres_at_the_same_solid_volume():
    from demcal_yade.packing import fill_cylinder_to_volume
    from demcal_yade.contact.agglomerates import touching_pairs
    species, counts = _mix_species(), {"RHB": 45, "RRS": 411}
    lumps = _agglomerates()                         # schema defaults: lumps of 4, 10 %
    sp, fill_counts = lumps.lumped_fill(species, counts)
    assert fill_counts == {"RHB": 45, "RRS": 411 - 4 * 10, "RRS@lump": 10}   # round(0.1 x 411 / 4)
    lump_sp = next(s for s in sp if s.kind == "lump")
    rrs = next(s for s in sp if s.material == "RRS" and s.kind == "sphere")
    assert lump_sp.mean_solid_volume() == pytest.approx(4 * rrs.mean_solid_volume())
    placed, _ = fill_cylinder_to_volume(1, sp, fill_counts, 0.021, 0.0, 0.3)
    lumped = [p for p in placed if p.is_lump]
    assert len(lumped) == 10 and all(len(p.spheres) == 4 for p in lumped)
    for p in lumped:                                # each lump one bonded cluster
        assert len(touching_pairs(p.spheres)) >= 3
        assert np.all((p.spheres[:, 3] >= 2e-3) & (p.spheres[:, 3] <= 3e-3))
    # lumps overlap no other particle (the fill's rule holds for them too)
    others = np.vstack([p.spheres for p in placed if not p.is_lump])
    for p in lumped:
        for x, y, z, r in p.spheres:
            gap = np.linalg.norm(others[:, :3] - (x, y, z), axis=1) - others[:, 3] - r
            assert gap.min() >= 0


def test_lumps_of_a_clump_material_are_refused():
    with pytest.raises(ValueError, match="only sphere materials lump"):
        _agglomerates(materials=["RHB"]).lumped_fill(_mix_species(), {"RHB": 45, "RRS": 411})


def test_hold_relaxation_clock_runs_on_lab_time_during_the_hold_only():
    from demcal_yade.contact.hold_relaxation import HoldRelaxation
    relax = HoldRelaxation(model=None, settings=mechanism_entry("hold_relaxation", 1.0, 1.0))
    assert relax.clock(0.3) == pytest.approx(0.3)   # default: simulated time (the probes)
    relax._restart_clock(0.0, now=0.0)              # frozen through settle and press
    assert relax.clock(0.2) == 0.0
    relax._restart_clock(60.0 / 0.05, now=0.2)      # the 0.05 s hold stands for the lab's 60 s
    assert relax.clock(0.225) == pytest.approx(30.0)
    assert relax.clock(0.25) == pytest.approx(60.0)
    relax._restart_clock(0.0, now=0.25)             # after the hold: no further relaxation
    assert relax.clock(1.0) == pytest.approx(60.0)
    assert relax.relaxed_share(60.0) == pytest.approx(0.3 * (1 - math.exp(-6.0)))


def test_consolidated_pull_off_carries_into_the_mat_bonds():
    """With consolidation_adhesion, a bond's adhesive part is its contact's own pull-off at the end
    of the hold (A0 + min(c delta_max, cap)), not the pair's bare JKR value (before 2026-12-16 the
    mechanism could not act on the bending peak at all)."""
    from demcal_yade.contact.compaction_bonds import CompactionBonds
    from demcal_yade.contact.consolidation_adhesion import ConsolidationAdhesion
    from demcal_yade.jkr import pull_off_force

    cfg = with_mechanisms({"name": "consolidation_adhesion", "growth": 50.0, "cap": 0.01})
    profile = sorted(cfg["bending_profiles"])[0]
    p = bending_params(cfg, profile, 1)
    entries = {m["name"]: m for m in p["contact_model"]["mechanisms"] if isinstance(m, dict)}

    class Model:
        pairs = p["pairs"]

        @staticmethod
        def mechanism(name):
            return None

    con = ConsolidationAdhesion(Model, entries["consolidation_adhesion"])
    a0 = 1e-3
    con.state = {(7, 3): [10, 2e-5, a0], (4, 9): [12, 1.0, a0]}   # (iterMadeReal, delta_max, A0)
    po = con.pull_offs()
    assert po[(3, 7)] == pytest.approx(a0 + con.growth * 2e-5)      # keys sorted as the bonds' are
    assert po[(4, 9)] == pytest.approx(a0 + con.cap)                 # saturated at the cap
    bonds = CompactionBonds(Model, entries["compaction_bonds"])
    bare = bonds.strengths("RRS-RRS", 1e-3, 0.1)
    own = bonds.strengths("RRS-RRS", 1e-3, 0.1, pull_off=po[(4, 9)])
    jkr = pull_off_force(float(Model.pairs["RRS-RRS"]["surface_energy"]), 1e-3)
    factor = float(entries["compaction_bonds"]["bond_factor"])
    assert own[0] - bare[0] == pytest.approx(factor * (po[(4, 9)] - jkr))

"""Turn a study config + profile + seed + factor levels into the one JSON a YADE script reads.

Everything physical is decided here, in one place, so that the YADE scripts hard-code nothing and
every run's parameters are written next to its result (`params.json`).

Fidelity scaling rules (profile keys), each with its reason:
  particle_scale s       every particle length x s (coarse graining: fewer particles)
    -> surface energy x s^2: adhesion ~ gamma R, weight ~ R^3, so the Bond number
       Bo = 1.5 pi gamma R* / (m g) is unchanged
    -> rolling friction unchanged: mu_r is dimensionless, the torque mu_r Fn R scales itself
  geometry_scale         cylinder diameter, height and fill x g (keeps enough particles across)
  stiffness_reduction k  particle Young's moduli / k; the time step, a fraction dt_safety of the
                         P-wave step of the scaled particles, grows as sqrt(k) s; walls keep steel's E
    -> surface energy by the profile's adhesion_under_stiffness_reduction: keep_pull_off (unchanged:
       the JKR pull-off 1.5 pi gamma R* and the Bond number stay; the work to separate a contact,
       ~ gamma^(5/3) R^(4/3) E^(-2/3), grows as k^(2/3)) or keep_separation_work (x k^(-2/5):
       that work stays, the pull-off falls; Washino, Chan & Tanaka 2018, Powder Technol. 325)
  lift_speed_factor      lift speed x f (the lab's 100 mm/min would cost most of the run)
"""
from __future__ import annotations

import copy
import math

from demcal.config import profile_settings
from demcal.errors import UserError

PAIR_FIELDS = ("restitution", "static_friction", "rolling_friction", "surface_energy")


def young_modulus(m: dict) -> float:
    if "young_modulus" in m:
        return float(m["young_modulus"])
    return 2.0 * float(m["shear_modulus"]) * (1.0 + float(m["poisson_ratio"]))


def apply_factor_levels(cfg: dict, levels: dict) -> dict:
    """Pairs with each factor's property set to its actual level; others keep the baseline."""
    pairs = copy.deepcopy(cfg["contact"]["pairs"])
    factors = cfg.get("factors", {})
    for fid, value in levels.items():
        if fid not in factors:
            raise UserError(f"--set {fid}: not a factor id of this study (have {sorted(factors)})")
        f = factors[fid]
        pairs[f["pair"]][f["parameter"]] = float(value)
    return pairs


def parse_set_options(items) -> dict:
    out = {}
    for item in items or []:
        if "=" not in item:
            raise UserError(f"--set {item!r}: write FACTOR=VALUE, e.g. --set X9=0.53")
        k, v = item.split("=", 1)
        try:
            out[k.strip()] = float(v)
        except ValueError:
            raise UserError(f"--set {item!r}: {v!r} is not a number") from None
    return out


def with_profile_overrides(cfg: dict, profile: str, items) -> dict:
    """A copy of cfg whose profile `profile` has the `--profile-set KEY=VALUE` items applied.

    Only keys the profile already has may change (a typo must not pass as a new knob), and the
    result is validated again, so a value out of range is refused before any simulation.
    """
    if not items:
        return cfg
    from demcal.config import validate_config

    prof = profile_settings(cfg, profile)
    for item in items:
        if "=" not in item:
            raise UserError(f"--profile-set {item!r}: write KEY=VALUE, e.g. --profile-set dt_safety=0.15")
        key, value = (t.strip() for t in item.split("=", 1))
        if key not in prof:
            raise UserError(f"--profile-set {item!r}: profile {profile!r} has no key {key!r}; "
                            f"its keys are {sorted(prof)}")
        try:
            prof[key] = float(value)
        except ValueError:
            raise UserError(f"--profile-set {item!r}: {value!r} is not a number") from None
    out = copy.deepcopy(cfg)
    out["profiles"][profile] = prof
    return validate_config(out, source=f"profile {profile!r} with --profile-set")


# The profile key of the adhesion rule: it sets how a run is scaled, so it is no numeric knob
# of the YADE script (kept out of `numerics`); a bending profile may override it like k.
ADHESION_RULE_KEY = "adhesion_under_stiffness_reduction"


def surface_energy_stiffness_factor(prof: dict, k: float) -> float:
    """What the surface energy is multiplied by at stiffness_reduction k (see the module doc).

    The rule is a profile key because it belongs to the approximation a profile makes: `tiny`
    keeps the pull-off, a profile at near-real stiffness may keep the separation work."""
    rule = prof.get(ADHESION_RULE_KEY, "keep_pull_off")
    if rule == "keep_pull_off":
        return 1.0
    if rule == "keep_separation_work":
        return k ** -0.4
    raise UserError(f"profiles.*.{ADHESION_RULE_KEY}: {rule!r} is not a rule; "
                    "use keep_pull_off or keep_separation_work")


def _common(cfg, profile, seed, levels):
    prof = profile_settings(cfg, profile)
    s = float(prof.get("particle_scale", 1.0))
    k = float(prof.get("stiffness_reduction", 1.0))
    mats = {}
    for name, m in cfg["materials"].items():
        e = young_modulus(m)
        if m.get("role", "particle") == "particle":
            e /= k
        mats[name] = {"density": float(m["density"]), "young_modulus": e,
                      "poisson_ratio": float(m["poisson_ratio"])}
    walls = sorted(n for n, m in cfg["materials"].items() if m.get("role") == "wall")
    pairs = apply_factor_levels(cfg, levels)
    energy_scale = s * s * surface_energy_stiffness_factor(prof, k)
    for p in pairs.values():
        p["surface_energy"] = float(p.get("surface_energy", 0.0)) * energy_scale
    particles = {}
    for name, p in cfg["particles"].items():
        if p["shape"] == "sphere":
            particles[name] = {"shape": "sphere", "radius_min": p["radius_min"] * s,
                               "radius_max": p["radius_max"] * s}
        else:
            particles[name] = {"shape": "clump",
                               "spheres": [[c * s for c in sph] for sph in p["spheres"]]}
    contact = cfg["contact"]
    default_pair = contact.get("default_pair") or sorted(pairs)[0]
    a, b = default_pair.split("-")
    ref = particles[a]
    r_ref = (ref["radius_min"] + ref["radius_max"]) / 2 if ref["shape"] == "sphere" \
        else max(sph[3] for sph in ref["spheres"])
    ma, mb = mats[a], mats[b]
    e_eff = 1.0 / ((1 - ma["poisson_ratio"] ** 2) / ma["young_modulus"]
                   + (1 - mb["poisson_ratio"] ** 2) / mb["young_modulus"])
    mechanisms = []
    for entry in contact["mechanisms"]:
        entry = {"name": entry} if isinstance(entry, str) else dict(entry)
        if entry["name"] == "rolling_constant_torque":
            entry.setdefault("reference_radius", r_ref)
            entry.setdefault("reference_effective_modulus", e_eff)
        mechanisms.append(entry)
    return prof, {
        "seed": int(seed),
        "profile": profile,
        "gravity": float(cfg.get("gravity", 9.81)),
        "materials": mats,
        "wall_materials": walls,
        "pairs": pairs,
        "contact_model": {"mechanisms": mechanisms, "default_pair": default_pair,
                          "pair_update_period": int(contact.get("pair_update_period", 10))},
        "particles": particles,
        "mix": copy.deepcopy(cfg["mix"]),
        "factor_levels": {k2: float(v) for k2, v in sorted(levels.items())},
    }


def repose_params(cfg: dict, profile: str, seed: int, levels: dict | None = None) -> dict:
    prof, out = _common(cfg, profile, seed, levels or {})
    g = float(prof.get("geometry_scale", 1.0))
    rt = cfg["repose_test"]
    out["repose"] = {
        "cylinder_radius": rt["cylinder_inner_diameter"] / 2 * g,
        "cylinder_height": rt["cylinder_height"] * g,
        "fill_height": rt["fill_height"] * g,
        "lift_speed": rt["lift_speed"] * float(prof.get("lift_speed_factor", 1.0)),
        "cylinder_segments": int(rt.get("cylinder_segments", 24)),
        "wall_material": rt.get("wall_material", "steel"),
        "settled_solid_fraction": float(rt.get("settled_solid_fraction", 0.55)),
    }
    out["numerics"] = {key: prof[key] for key in prof if key not in
                       ("particle_scale", "geometry_scale", "stiffness_reduction", "lift_speed_factor",
                        ADHESION_RULE_KEY)}
    out["numerics"].setdefault("check_every", 200)
    return out


BENDING_SCALING_KEYS = ("particle_scale", "stiffness_reduction", "bonded_stiffness_reduction",
                        "geometry_scale",
                        "ram_speed_factor", "loading_speed_factor")


def bending_profile(cfg: dict, profile: str) -> dict:
    """The mat profile: `profiles.NAME` (particle_scale, stiffness_reduction, dt_safety) overlaid
    with `bending_profiles.NAME` (geometry, speeds, simulated times, numerics)."""
    prof = profile_settings(cfg, profile)
    try:
        bprof = copy.deepcopy(cfg["bending_profiles"][profile])
    except KeyError:
        raise UserError(f"profile {profile!r} has no mat settings; config.bending_profiles has "
                        f"{sorted(cfg.get('bending_profiles', {}))}") from None
    merged = {k: prof[k] for k in ("particle_scale", "stiffness_reduction", "dt_safety", ADHESION_RULE_KEY)
              if k in prof}
    merged.update(bprof)
    return merged


def bending_params(cfg: dict, profile: str, seed: int, levels: dict | None = None) -> dict:
    """Parameter JSON of yade_scripts/bending.py.

    Scaling of the mat sequence: geometry_scale g multiplies the specimen mould, the fill height,
    the span and the pin radii; the press acts at the lab pressure (max_force over the lab mould
    area) on the simulated mould area, divided by stiffness_reduction k when
    `pressure_follows_stiffness` (the same p/E*, hence the same compaction strain, with the softer
    particles). Bond strengths are then computed at lab scale (`force_scale` = lab pressure /
    simulated pressure multiplies the hold contact forces), so the bending stress is in lab units.
    """
    bprof = bending_profile(cfg, profile)
    cfg2 = copy.deepcopy(cfg)
    cfg2["profiles"][profile] = {**cfg2["profiles"][profile],
                                 **{k: bprof[k] for k in ("particle_scale", "stiffness_reduction",
                                                          ADHESION_RULE_KEY) if k in bprof}}
    _, out = _common(cfg2, profile, seed, levels or {})
    bt = cfg["bending_test"]
    g = float(bprof.get("geometry_scale", 1.0))
    k = float(bprof.get("stiffness_reduction", 1.0))
    lx, ly = float(bt["mould_length"]) * g, float(bt["mould_width"]) * g
    p_lab = float(bt["max_force"]) / (float(bt["lab_mould_length"]) * float(bt["lab_mould_width"]))
    p_sim = p_lab / k if bt.get("pressure_follows_stiffness", True) else p_lab
    if float(bt["span"]) * g >= lx:
        raise UserError("bending_test.span must be shorter than bending_test.mould_length")
    bonds = bt["bonds"]
    # the bonded phases (bond, unload, eject, bend) may use stiffer particles than the
    # compaction: the deflection at failure grows with 1/E, so a very soft mat bends far
    kb = float(bprof.get("bonded_stiffness_reduction", k))
    out["bonded_materials"] = copy.deepcopy(out["materials"])
    for name, m in out["bonded_materials"].items():
        if name not in out["wall_materials"]:
            m["young_modulus"] *= k / kb
    out["contact_model"]["mechanisms"].append({
        "name": "compaction_bonds", "bond_factor": float(bonds["bond_factor"]),
        "force_factor": float(bonds["force_factor"]), "shear_ratio": float(bonds["shear_ratio"]),
        "plastic_fraction": float(bonds.get("plastic_fraction", 1.0)),
        "elastic_overlap_scale": kb / k, "force_scale": p_lab / p_sim})
    out["bending"] = {
        "mould_length": lx, "mould_width": ly,
        "fill_height": float(bt["fill_height"]) * g,
        "settled_solid_fraction": float(bt.get("settled_solid_fraction", 0.5)),
        "wall_material": bt.get("wall_material", "steel"),
        "lab_pressure_Pa": p_lab, "pressure_Pa": p_sim, "max_force": p_sim * lx * ly,
        "ram_speed": float(bt["ram_speed"]) * float(bprof.get("ram_speed_factor", 1.0)),
        "unload_speed": float(bt["ram_speed"]) * float(bprof.get("ram_speed_factor", 1.0)),
        "hold_time": float(bprof["hold_time"]), "lab_hold_time": float(bt["hold_time"]),
        "eject_time": float(bprof["eject_time"]),
        "span": float(bt["span"]) * g, "support_radius": float(bt["support_radius"]) * g,
        "pin_radius": float(bt["pin_radius"]) * g,
        "loading_speed": float(bt["loading_speed"]) * float(bprof.get("loading_speed_factor", 1.0)),
        "stop_drop_fraction": float(bt.get("stop_drop_fraction", 0.3)),
        "max_deflection_factor": float(bt.get("max_deflection_factor", 0.6)),
        "post_peak_travel_factor": float(bt.get("post_peak_travel_factor", 0.1)),
        "bond_reach": float(bonds.get("reach", 1.0)),
        "pin_segments": int(bt.get("pin_segments", 24)),
        "pin_gap_factor": float(bt.get("pin_gap_factor", 0.05)),
        "floor_clearance_factor": float(bt.get("floor_clearance_factor", 1.0)),
    }
    out["numerics"] = {key: bprof[key] for key in bprof if key not in BENDING_SCALING_KEYS
                       and key not in ("hold_time", "eject_time", ADHESION_RULE_KEY)}
    for key, default in (("check_every", 20), ("record_every", 20), ("smoothing_window", 5),
                         ("generation_solid_fraction", 0.3), ("clump_discretization", 12),
                         ("domain_radius_factor", 3.0), ("blowup_factor", 2.0),
                         ("unload_free_force_fraction", 1e-3)):
        out["numerics"].setdefault(key, default)
    return out

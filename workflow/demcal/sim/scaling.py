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

from demcal.config import profile_settings, run_defaults, schema_defaults
from demcal.errors import UserError

PAIR_FIELDS = ("restitution", "static_friction", "rolling_friction", "surface_energy")
# keys of a repose profile that scale the model; the others are numerics of the YADE script
SCALING_KEYS = ("particle_scale", "geometry_scale", "stiffness_reduction", "lift_speed_factor")


def resolved_profile(cfg: dict, name: str) -> dict:
    """profiles.NAME with every knob it leaves out at its schema `x-run-default`."""
    return {**run_defaults("repose_profile"), **profile_settings(cfg, name)}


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


# The profile key of the adhesion rule: it sets how a run is scaled, so it is no numeric knob
# of the YADE script (kept out of `numerics`); a bending profile may override it like k.
ADHESION_RULE_KEY = "adhesion_under_stiffness_reduction"


def surface_energy_stiffness_factor(prof: dict, k: float) -> float:
    """What the surface energy is multiplied by at stiffness_reduction k (see the module doc).

    The rule is a profile key because it belongs to the approximation a profile makes: `tiny`
    keeps the pull-off, a profile at near-real stiffness may keep the separation work."""
    rule = prof[ADHESION_RULE_KEY]
    if rule == "keep_pull_off":
        return 1.0
    if rule == "keep_separation_work":
        return k ** -0.4
    raise UserError(f"profiles.*.{ADHESION_RULE_KEY}: {rule!r} is not a rule; "
                    "use keep_pull_off or keep_separation_work")


def mechanism_entry(entry, s: float, k: float) -> dict:
    """One contact.mechanisms entry as the YADE side reads it: a mapping with the schema's
    defaults of a candidate mechanism filled in and its lab-scale values brought to the profile
    (particle_scale s, stiffness_reduction k), by the rules of docs/mechanisms.md:
      forces that must keep their ratio to the weight (Bond number, as the JKR pull-off does)
      scale as s^3: surface tension x s^2 (bridge force ~ gamma R), bond strength and the
      consolidation cap x s^3; an overlap at a given force grows as s^(5/3) k^(2/3) (Hertz), so
      the consolidation growth (N/m) is x s^(4/3) k^(-2/3); a given bridge volume x s^3."""
    entry = {"name": entry} if isinstance(entry, str) else copy.deepcopy(dict(entry))
    name = entry["name"]
    for key, value in schema_defaults(f"mechanism_{name}").items():
        entry.setdefault(key, value)
    if name == "capillary_bridges":
        entry["surface_tension"] = float(entry["surface_tension"]) * s * s
        if entry.get("bridge_volume") is not None:
            entry["bridge_volume"] = float(entry["bridge_volume"]) * s ** 3
    elif name == "consolidation_adhesion":
        entry["growth"] = float(entry["growth"]) * s ** (4.0 / 3.0) * k ** (-2.0 / 3.0)
        entry["cap"] = float(entry["cap"]) * s ** 3
    elif name == "agglomerates":
        entry["bond_strength"] = float(entry["bond_strength"]) * s ** 3
    return entry


def scaled_model(cfg, prof: dict, profile: str, seed, levels):
    """What every test shares: materials, pairs at the factor levels, particles, contact model,
    mix, scaled by the resolved profile `prof`."""
    s = float(prof["particle_scale"])
    k = float(prof["stiffness_reduction"])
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
        p["surface_energy"] = float(p["surface_energy"]) * energy_scale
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
        entry = mechanism_entry(entry, s, k)
        if entry["name"] == "rolling_constant_torque":
            entry.setdefault("reference_radius", r_ref)
            entry.setdefault("reference_effective_modulus", e_eff)
        mechanisms.append(entry)
    return {
        "seed": int(seed),
        "profile": profile,
        "gravity": float(cfg["gravity"]),
        "materials": mats,
        "wall_materials": walls,
        "pairs": pairs,
        "contact_model": {"mechanisms": mechanisms, "default_pair": default_pair,
                          "pair_update_period": int(contact["pair_update_period"])},
        "particles": particles,
        "mix": copy.deepcopy(cfg["mix"]),
        "factor_levels": {k2: float(v) for k2, v in sorted(levels.items())},
    }

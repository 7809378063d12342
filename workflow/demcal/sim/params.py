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
    for p in pairs.values():
        p["surface_energy"] = float(p.get("surface_energy", 0.0)) * s * s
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
                       ("particle_scale", "geometry_scale", "stiffness_reduction", "lift_speed_factor")}
    out["numerics"].setdefault("check_every", 200)
    return out

"""The parameter JSON of yade_scripts/bending.py: the scaled model plus the mat sequence (mould,
press, hold, bonds, bending rig) and the mat profile's numerics, every value explicit."""
from __future__ import annotations

import copy

from demcal.config import run_defaults
from demcal.errors import UserError
from demcal.sim.scaling import ADHESION_RULE_KEY, resolved_profile, scaled_model

BENDING_SCALING_KEYS = ("particle_scale", "stiffness_reduction", "bonded_stiffness_reduction",
                        "geometry_scale",
                        "ram_speed_factor", "loading_speed_factor")


def bending_profile(cfg: dict, profile: str) -> dict:
    """The mat profile: `profiles.NAME` (particle_scale, stiffness_reduction, dt_safety, adhesion
    rule) overlaid with `bending_profiles.NAME` (geometry, speeds, simulated times, numerics), every
    knob it leaves out at its schema `x-run-default`."""
    prof = resolved_profile(cfg, profile)
    try:
        bprof = copy.deepcopy(cfg["bending_profiles"][profile])
    except KeyError:
        raise UserError(f"profile {profile!r} has no mat settings; config.bending_profiles has "
                        f"{sorted(cfg.get('bending_profiles', {}))}") from None
    merged = {k: prof[k] for k in ("particle_scale", "stiffness_reduction", "dt_safety", ADHESION_RULE_KEY)}
    merged.update(run_defaults("bending_profile"))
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
    out = scaled_model(cfg2, resolved_profile(cfg2, profile), profile, seed, levels or {})
    bt = cfg["bending_test"]
    g = float(bprof["geometry_scale"])
    k = float(bprof["stiffness_reduction"])
    lx, ly = float(bt["mould_length"]) * g, float(bt["mould_width"]) * g
    p_lab = float(bt["max_force"]) / (float(bt["lab_mould_length"]) * float(bt["lab_mould_width"]))
    p_sim = p_lab / k if bt["pressure_follows_stiffness"] else p_lab
    if float(bt["span"]) * g >= lx:
        raise UserError("bending_test.span must be shorter than bending_test.mould_length")
    bonds = bt["bonds"]
    # the bonded phases (bond, unload, eject, bend) may use stiffer particles than the
    # compaction: the deflection at failure grows with 1/E, so a very soft mat bends far
    # (absent: the compaction's k, a rule rather than a default)
    kb = float(bprof.get("bonded_stiffness_reduction", k))
    out["bonded_materials"] = copy.deepcopy(out["materials"])
    for name, m in out["bonded_materials"].items():
        if name not in out["wall_materials"]:
            m["young_modulus"] *= k / kb
    # compaction_bonds listed in contact.mechanisms is the diagnosis candidate: its own knob
    # (strength_scale) joins the one entry the mat test builds from bending_test.bonds
    mechs = out["contact_model"]["mechanisms"]
    listed = [m for m in mechs if m["name"] == "compaction_bonds"]
    mechs[:] = [m for m in mechs if m["name"] != "compaction_bonds"]
    strength_scale = float(listed[0].get("strength_scale", 1.0)) if listed else 1.0
    mechs.append({
        "name": "compaction_bonds", "strength_scale": strength_scale,
        "bond_factor": float(bonds["bond_factor"]),
        "force_factor": float(bonds["force_factor"]), "shear_ratio": float(bonds["shear_ratio"]),
        "plastic_fraction": float(bonds["plastic_fraction"]),
        "elastic_overlap_scale": kb / k, "force_scale": p_lab / p_sim})
    out["bending"] = {
        "mould_length": lx, "mould_width": ly,
        "fill_height": float(bt["fill_height"]) * g,
        "settled_solid_fraction": float(bt["settled_solid_fraction"]),
        "wall_material": bt["wall_material"],
        "lab_pressure_Pa": p_lab, "pressure_Pa": p_sim, "max_force": p_sim * lx * ly,
        "ram_speed": float(bt["ram_speed"]) * float(bprof["ram_speed_factor"]),
        "unload_speed": float(bt["ram_speed"]) * float(bprof["ram_speed_factor"]),
        "hold_time": float(bprof["hold_time"]), "lab_hold_time": float(bt["hold_time"]),
        "eject_time": float(bprof["eject_time"]),
        "span": float(bt["span"]) * g, "support_radius": float(bt["support_radius"]) * g,
        "pin_radius": float(bt["pin_radius"]) * g,
        "loading_speed": float(bt["loading_speed"]) * float(bprof["loading_speed_factor"]),
        "stop_drop_fraction": float(bt["stop_drop_fraction"]),
        "max_deflection_factor": float(bt["max_deflection_factor"]),
        "post_peak_travel_factor": float(bt["post_peak_travel_factor"]),
        "bond_reach": float(bonds["reach"]),
        "pin_segments": int(bt["pin_segments"]),
        "pin_gap_factor": float(bt["pin_gap_factor"]),
        "floor_clearance_factor": float(bt["floor_clearance_factor"]),
    }
    out["numerics"] = {key: bprof[key] for key in bprof if key not in BENDING_SCALING_KEYS
                       and key not in ("hold_time", "eject_time", ADHESION_RULE_KEY)}
    return out

"""The parameter JSON of yade_scripts/repose.py: the scaled model plus the cylinder-lifting test
and the profile's numerics, every value explicit (the YADE script has no defaults of its own)."""
from __future__ import annotations

from demcal.sim.scaling import ADHESION_RULE_KEY, SCALING_KEYS, resolved_profile, scaled_model


def repose_params(cfg: dict, profile: str, seed: int, levels: dict | None = None) -> dict:
    prof = resolved_profile(cfg, profile)
    out = scaled_model(cfg, prof, profile, seed, levels or {})
    g = float(prof["geometry_scale"])
    rt = cfg["repose_test"]
    out["repose"] = {
        "cylinder_radius": rt["cylinder_inner_diameter"] / 2 * g,
        "cylinder_height": rt["cylinder_height"] * g,
        "fill_height": rt["fill_height"] * g,
        "lift_speed": rt["lift_speed"] * float(prof["lift_speed_factor"]),
        "cylinder_segments": int(rt["cylinder_segments"]),
        "wall_material": rt["wall_material"],
        "settled_solid_fraction": float(rt["settled_solid_fraction"]),
    }
    out["numerics"] = {key: value for key, value in prof.items()
                       if key not in SCALING_KEYS and key != ADHESION_RULE_KEY}
    return out

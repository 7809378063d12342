"""A twin's hidden mechanism: strength S in [0, 1] -> the contact.mechanisms entry, and the config
overlay that switches it on.

One main parameter per mechanism moves with S, linearly from the mechanism's "off" value (S = 0:
it does nothing) to the top of the schema's documented range (`x-range`, S = 1), the scale
decide.py's signatures use (1 = the top of the range). Every other setting of the mechanism stays
at its schema default. At S = 0 the mechanism is left out of the list (exactly the baseline; some
off values, e.g. a mobile liquid share of 0, are outside what the schema accepts).
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from demcal.errors import UserError


@dataclass(frozen=True)
class Main:
    parameter: str
    off: float  # the value at which the mechanism does nothing
    why: str


MAIN = {
    "capillary_bridges": Main("mobile_liquid_share", 0.0, "no mobile water, no bridge (moisture stays 0.06)"),
    "consolidation_adhesion": Main("growth", 0.0, "no growth: the pull-off stays the JKR one"),
    "compaction_bonds": Main("strength_scale", 1.0, "x1: the calibrated mat bonds"),
    "hold_relaxation": Main("alpha", 0.0, "no relaxed share (tau stays 10 s)"),
    "particle_shape": Main("aspect_ratio", 1.0, "spheres stay spheres (every sphere particle material)"),
    "agglomerates": Main("lump_fraction", 0.0, "no lumps (lumps of 4, 10 mN bonds)"),
}
# Effects outside the diagnosis' library, for the twins that check it says "unexplained" rather
# than a wrong name: strength S moves calibrated pair properties, not a mechanism.
OUTSIDE = {
    "wall_friction": Main("static_friction", 0.0, "static friction of every particle-wall pair up by S x 0.4 "
                          "(0.4 -> 0.8 at S = 1): the steel cylinder, floor and mould grip harder"),
    # wall_friction at S = 0.8 moved no segment beyond the noise (2026-12-16): an effect the
    # recordings cannot see cannot test the "unexplained" verdict. Adhesion to the steel (moist
    # substrate sticking to cylinder, floor and mould) acts where no library mechanism does: only
    # on particle-wall contacts, which every library mechanism leaves at their calibrated values.
    "wall_adhesion": Main("surface_energy", 0.0, "surface energy of every particle-wall pair up by S x 1.0 J/m2 "
                          "(0 -> 1.0 at S = 1, about twice the calibrated particle-particle 0.54): "
                          "the moist substrate sticks to the steel"),
}
# the change at S = 1 of each out-of-library effect's pair property (added to the calibrated value)
OUTSIDE_SPAN = {"wall_friction": 0.4, "wall_adhesion": 1.0}
WALL_FRICTION_SPAN = OUTSIDE_SPAN["wall_friction"]
NONE = "none"
NAMES = (*MAIN, *OUTSIDE, NONE)


def documented_range(name: str) -> tuple[float, float]:
    """The schema's x-range of the mechanism's main parameter."""
    from demcal.config.load import _schema
    prop = _schema()["$defs"][f"mechanism_{name}"]["properties"][MAIN[name].parameter]
    lo, hi = prop["x-range"]
    return float(lo), float(hi)


def main_value(name: str, strength: float) -> float:
    top = documented_range(name)[1]
    off = MAIN[name].off
    return off + float(strength) * (top - off)


def check_choice(name: str, strength: float) -> None:
    """UserErrors naming the option, before anything runs."""
    if name not in NAMES:
        raise UserError(f"--mechanism {name!r}: not a mechanism of the library; use one of {', '.join(NAMES)}")
    if not (isinstance(strength, (int, float)) and math.isfinite(strength) and 0.0 <= strength <= 1.0):
        raise UserError(f"--strength {strength!r}: give a number in [0, 1] (0 = off, 1 = the top of the "
                        "mechanism's documented range)")
    if name == NONE and strength != 0:
        raise UserError(f"--strength {strength!r}: --mechanism none is the baseline model, it has no strength; "
                        "leave --strength out")


def sphere_materials(cfg: dict) -> list[str]:
    return sorted(n for n, p in cfg["particles"].items() if p["shape"] == "sphere")


def wall_pairs(cfg: dict) -> list[str]:
    walls = {n for n, m in cfg["materials"].items() if m.get("role") == "wall"}
    return sorted(p for p in cfg["contact"]["pairs"] if set(p.split("-")) & walls)


def outside_pairs(name: str, strength: float, cfg: dict) -> dict | None:
    """contact.pairs changes of an out-of-library effect at this strength (None for the others)."""
    if name not in OUTSIDE or strength == 0:
        return None
    pairs, prop = cfg["contact"]["pairs"], OUTSIDE[name].parameter
    return {p: {prop: float(pairs[p][prop]) + float(strength) * OUTSIDE_SPAN[name]} for p in wall_pairs(cfg)}


def mechanism_entry(name: str, strength: float, cfg: dict) -> dict | None:
    """The contact.mechanisms entry at this strength; None when the model is the baseline (or the
    effect is outside the library: outside_pairs)."""
    if name == NONE or name in OUTSIDE or strength == 0:
        return None
    value = main_value(name, strength)
    if name == "particle_shape":
        return {"name": name, "aspect_ratio": {m: value for m in sphere_materials(cfg)}}
    return {"name": name, MAIN[name].parameter: value}


def overlay(base_config: Path, cfg: dict, entry: dict | None, force_factor: float | None = None,
            pairs: dict | None = None) -> dict:
    """A config that extends base_config with the entry listed and (if given) the re-tuned
    compaction-bond force_factor. Lists replace in `extends`, so the whole list is written."""
    from demcal.paths import ROOT
    base = Path(base_config).resolve()
    # relative to the repository root where it lies inside it (what `extends` resolves against): portable
    over: dict = {"extends": str(base.relative_to(ROOT) if base.is_relative_to(ROOT) else base)}
    if entry is not None:
        mechs = [m for m in copy.deepcopy(cfg["contact"]["mechanisms"])
                 if (m if isinstance(m, str) else m["name"]) != entry["name"]]
        over["contact"] = {"mechanisms": mechs + [copy.deepcopy(entry)]}
    if pairs:
        over.setdefault("contact", {})["pairs"] = pairs  # merged key by key into the calibrated pairs
    if force_factor is not None:
        over["bending_test"] = {"bonds": {"force_factor": float(force_factor)}}
    return over


def merged_config(cfg: dict, over: dict) -> dict:
    """The overlay applied to the loaded base config, validated (defaults filled), as load_config
    would give it from the written overlay file."""
    from demcal.config.load import deep_merge, validate_config
    return validate_config(deep_merge(cfg, {k: v for k, v in over.items() if k != "extends"}),
                           source="twin overlay")


def write_overlay(path: Path, over: dict, comment: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(f"# {line}\n" for line in comment.splitlines()) + yaml.safe_dump(over, sort_keys=False))
    return path

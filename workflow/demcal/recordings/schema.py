"""The keys recordings.yaml may hold, and the refusal of any other key (a typo must not be ignored)."""
from __future__ import annotations

from demcal.errors import UserError

TOP_KEYS = ("source", "notes", "pile", "compression", "bending", "scalars")
PILE_KEYS = ("photos", "angle_deg", "notes")
PHOTO_KEYS = ("file", "mm_per_px", "reference", "floor_row", "polarity", "level")
REFERENCE_KEYS = ("length_mm", "from_px", "to_px")
MEASURED_KEYS = ("repeats", "mean", "n", "sd", "notes")
COMPRESSION_KEYS = ("settings", "curves", "notes")
COMPRESSION_SETTINGS = ("ram_speed_m_s", "max_force_N", "hold_time_s")
BENDING_KEYS = ("strength_Pa", "curves", "notes")
CURVE_KEYS = ("file", "notes")

# scalar names must end in an SI unit so the number's unit is never a guess
SI_SUFFIXES = ("_kg_m3", "_m_s", "_m", "_Pa", "_N", "_s", "_deg", "_fraction", "_J_m2", "_kg")


def check_keys(mapping, allowed, *, where: str, source: str) -> None:
    """Refuse a non-mapping or any key outside `allowed`; `where` names the place (e.g. 'pile')."""
    if not isinstance(mapping, dict):
        raise UserError(f"{source}: '{where}' must be a mapping of keys, got {type(mapping).__name__}")
    unknown = [str(k) for k in mapping if k not in allowed]
    if unknown:
        raise UserError(f"{source}: unknown key '{where + '.' if where else ''}{unknown[0]}' "
                        f"(allowed here: {', '.join(allowed)}); see docs/recordings.md")


def check_si_name(name: str, *, source: str) -> None:
    if not any(str(name).endswith(s) for s in SI_SUFFIXES):
        raise UserError(f"{source}: scalar 'scalars.{name}' has no SI unit suffix "
                        f"(end the name in one of {', '.join(SI_SUFFIXES)}, value in that unit)")

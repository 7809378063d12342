"""Read recordings.yaml and everything it names; validate before any simulation runs."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml

from demcal.errors import UserError
from demcal.recordings.curves import BendingCurve, CompressionCurve, load_bending_curve, load_compression_curve
from demcal.recordings.measured import Measured, _number, parse_measured
from demcal.recordings.photos import PilePhoto, load_photo
from demcal.recordings.schema import (
    BENDING_KEYS, COMPRESSION_KEYS, COMPRESSION_SETTINGS, CURVE_KEYS, PILE_KEYS, TOP_KEYS, check_keys, check_si_name,
)

FILE_NAME = "recordings.yaml"


@dataclass(frozen=True)
class Recordings:
    folder: str
    source: str = ""
    notes: str = ""
    photos: list[PilePhoto] = field(default_factory=list)  # replicates of the pile
    angle_deg: Measured | None = None
    compression_settings: dict = field(default_factory=dict)  # SI numbers as given
    compression_curves: list[CompressionCurve] = field(default_factory=list)
    bending_strength_Pa: Measured | None = None
    bending_curves: list[BendingCurve] = field(default_factory=list)
    scalars: dict[str, Measured] = field(default_factory=dict)

    def what(self) -> list[str]:
        """One phrase per kind of recording present (for logs and reports)."""
        out = []
        if self.photos:
            out.append(f"{len(self.photos)} pile photo(s)")
        if self.angle_deg:
            out.append(f"angle {self.angle_deg.mean:g} deg (n={self.angle_deg.n})")
        if self.compression_curves:
            out.append(f"{len(self.compression_curves)} compression curve(s)")
        if self.bending_strength_Pa:
            out.append(f"bending strength {self.bending_strength_Pa.mean:g} Pa (n={self.bending_strength_Pa.n})")
        if self.bending_curves:
            out.append(f"{len(self.bending_curves)} bending curve(s)")
        out += [f"{k} = {v.mean:g}" for k, v in self.scalars.items()]
        return out


def _curve_files(raw, *, field: str, source: str) -> list[tuple[str, str]]:
    """(field, file name) per curve: a list of names or of {file: ...} mappings."""
    if not isinstance(raw, list) or not raw:
        raise UserError(f"{source}: '{field}' must be a non-empty list of CSV files")
    out = []
    for i, item in enumerate(raw):
        where = f"{field}[{i}]"
        if isinstance(item, dict):
            check_keys(item, CURVE_KEYS, where=where, source=source)
            item = item.get("file")
        if not isinstance(item, str):
            raise UserError(f"{source}: '{where}' must name a CSV file, got {item!r}")
        out.append((where, item))
    return out


def _with_field(func, path: Path, *, where: str, source: str):
    try:
        return func(path)
    except UserError as exc:
        raise UserError(f"{source}: '{where}': {exc}") from None


def load_recordings(folder: str | Path) -> Recordings:
    folder = Path(folder)
    path = folder / FILE_NAME
    source = str(path)
    if not path.is_file():
        raise UserError(f"{source}: not found; a recordings folder holds {FILE_NAME} (docs/recordings.md)")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise UserError(f"{source}: not valid YAML ({exc})") from None
    raw = raw or {}
    check_keys(raw, TOP_KEYS, where="", source=source)
    if not any(k in raw for k in ("pile", "compression", "bending", "scalars")):
        raise UserError(f"{source}: records nothing; give at least one of pile, compression, bending, scalars")
    kw: dict = {"folder": str(folder), "source": str(raw.get("source", "")), "notes": str(raw.get("notes", ""))}

    if "pile" in raw:
        pile = raw["pile"]
        check_keys(pile, PILE_KEYS, where="pile", source=source)
        photos = pile.get("photos", [])
        if not isinstance(photos, list):
            raise UserError(f"{source}: 'pile.photos' must be a list (one entry per replicate photo)")
        kw["photos"] = [load_photo(folder, p, field=f"pile.photos[{i}]", source=source) for i, p in enumerate(photos)]
        if "angle_deg" in pile:
            kw["angle_deg"] = parse_measured(pile["angle_deg"], field="pile.angle_deg", source=source)

    if "compression" in raw:
        comp = raw["compression"]
        check_keys(comp, COMPRESSION_KEYS, where="compression", source=source)
        settings = comp.get("settings", {})
        check_keys(settings, COMPRESSION_SETTINGS, where="compression.settings", source=source)
        kw["compression_settings"] = {k: _number(v, field=f"compression.settings.{k}", source=source)
                                      for k, v in settings.items()}
        if "curves" in comp:
            kw["compression_curves"] = [
                _with_field(load_compression_curve, folder / name, where=where, source=source)
                for where, name in _curve_files(comp["curves"], field="compression.curves", source=source)]

    if "bending" in raw:
        bend = raw["bending"]
        check_keys(bend, BENDING_KEYS, where="bending", source=source)
        if "strength_Pa" in bend:
            kw["bending_strength_Pa"] = parse_measured(bend["strength_Pa"], field="bending.strength_Pa", source=source)
        if "curves" in bend:
            kw["bending_curves"] = [
                _with_field(load_bending_curve, folder / name, where=where, source=source)
                for where, name in _curve_files(bend["curves"], field="bending.curves", source=source)]

    if "scalars" in raw:
        scalars = raw["scalars"]
        if not isinstance(scalars, dict):
            raise UserError(f"{source}: 'scalars' must be a mapping name_unit: value")
        for name in scalars:
            check_si_name(name, source=source)
        kw["scalars"] = {str(k): parse_measured(v, field=f"scalars.{k}", source=source) for k, v in scalars.items()}
    return Recordings(**kw)

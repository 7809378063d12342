"""Simulated run folders -> the objects demcal.recordings hands to the diagnosis.

A repose run (`demcal repose --out DIR`: DIR/result.json + DIR/yade/particles.csv) gives its
angle and a pile profile measured like a photo: the particles are rendered as a front view at a
known pixel size (demcal.imaging.render) and measured by demcal.imaging.profile.pile_profile,
the code every recorded photo goes through. A bending run (`demcal bending --out DIR`:
DIR/result.json, DIR/compression.csv, DIR/bending.csv) gives its strength and its curves as
demcal.recordings.curves.CompressionCurve / BendingCurve.

Phase names: the YADE script marks its compression rows 'compress', 'hold', 'bonded-hold',
'unload'; the recordings (and the segment functions) use 'press', 'hold', 'unload'. 'bonded-hold'
is dropped: it is a rebuilt scene (the bonded law replaces the contact law, so the force jumps),
which no lab curve has; the ram stands still in it, so 'unload' still starts where 'hold' ended.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from demcal.errors import UserError
from demcal.imaging.profile import PileProfile, pile_profile
from demcal.imaging.render import front_view_floor_row, render_front_view
from demcal.recordings.curves import BendingCurve, CompressionCurve

PHASE_NAMES = {"compress": "press", "hold": "hold", "unload": "unload"}  # YADE -> recordings
DROPPED_PHASES = ("bonded-hold",)
PIXELS_PER_RADIUS = 5.0  # default render scale: the one demcal repose measures its own views at


@dataclass(frozen=True)
class ReposeRun:
    folder: str
    seed: int | None
    angle_deg: float  # the geometric angle the calibration targets (result.json angle_deg)
    angle_image_deg: float | None
    profile: PileProfile  # azimuth-0 front view, measured like a photo


@dataclass(frozen=True)
class BendingRun:
    folder: str
    seed: int | None
    profile: str | None  # the fidelity profile: forces and lengths of the mat scale with it
    strength_Pa: float
    compression: CompressionCurve
    bending: BendingCurve


def run_kind(folder: Path) -> str:
    """'repose' or 'bending', told apart by the files each CLI writes; UserError otherwise."""
    folder = Path(folder)
    if not folder.is_dir():
        raise UserError(f"--runs {folder}: not a folder; give run folders written by "
                        "`demcal repose --out DIR` or `demcal bending --out DIR`")
    if not (folder / "result.json").is_file():
        raise UserError(f"--runs {folder}: no result.json, so not a finished simulated run "
                        "(rerun it, or leave it out)")
    if (folder / "bending.csv").is_file() and (folder / "compression.csv").is_file():
        return "bending"
    if (folder / "yade" / "particles.csv").is_file():
        return "repose"
    raise UserError(f"--runs {folder}: neither a repose run (yade/particles.csv) nor a bending run "
                    "(compression.csv and bending.csv); give folders written by demcal repose / demcal bending")


def check_one_setting(folders: list[Path], kind: str) -> None:
    """Runs of one kind must differ only in their seed: their spread is the seed noise."""
    def setting(f):
        p = _result(f).get("parameters", {})
        return {k: v for k, v in p.items() if k != "seed"}
    first = setting(folders[0]) if folders else None
    for f in folders[1:]:
        s = setting(f)
        if s != first:
            key = next(k for k in sorted(set(s) | set(first)) if s.get(k) != first.get(k))
            raise UserError(f"--runs {f}: its '{key}' differs from {folders[0]}'s; the {kind} runs of one "
                            "diagnosis must differ only in their seed (same config, profile and levels)")


def _result(folder: Path) -> dict:
    path = Path(folder) / "result.json"
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise UserError(f"{path}: not a readable result ({exc}); rerun the simulation") from None


def default_pixel_size_m(particles: pd.DataFrame) -> float:
    return float(particles["radius"].median()) / PIXELS_PER_RADIUS


def pile_photo(particles: pd.DataFrame, pixel_size_m: float) -> np.ndarray:
    """The simulated pile as a front-view 'photo' (dark pile on white, floor = bottom image edge)."""
    return render_front_view(particles, pixel_size_m=pixel_size_m, azimuth_deg=0.0)


def profile_of_particles(particles: pd.DataFrame, pixel_size_m: float) -> PileProfile:
    img = pile_photo(particles, pixel_size_m)
    # the render's floor is exact, so no tilt is fitted (a photo with floor_row is measured the same way)
    return pile_profile(img, pixel_size_m=pixel_size_m, floor_row=front_view_floor_row(img))


def load_repose_run(folder: Path, *, pixel_size_m: float | None = None) -> ReposeRun:
    from demcal.measure.particles import load_particles
    folder = Path(folder)
    res = _result(folder)
    angle = res.get("angle_deg")
    if not isinstance(angle, (int, float)) or not math.isfinite(angle):
        raise UserError(f"{folder / 'result.json'}: no finite angle_deg; not a repose result")
    df = load_particles(folder / "yade" / "particles.csv")
    px = pixel_size_m or default_pixel_size_m(df)
    try:
        prof = profile_of_particles(df, px)
    except UserError as exc:
        raise UserError(f"{folder}: the rendered pile could not be measured ({exc})") from None
    return ReposeRun(str(folder), res.get("seed"), float(angle), res.get("angle_image_deg"), prof)


def compression_curve(path: Path) -> CompressionCurve:
    """compression.csv of a bending run (time_s, displacement_m [m, ram travel from first touch
    position], force_N, phase) with the recordings' phase names."""
    df = pd.read_csv(path)
    missing = [c for c in ("time_s", "displacement_m", "force_N", "phase") if c not in df.columns]
    if missing:
        raise UserError(f"{path}: missing column '{missing[0]}'; not a compression.csv of demcal bending")
    df = df[~df["phase"].isin(DROPPED_PHASES)]
    unknown = sorted(set(df["phase"]) - set(PHASE_NAMES))
    if unknown:
        raise UserError(f"{path}: unknown phase {unknown[0]!r} (known: {', '.join(PHASE_NAMES)})")
    df = df.loc[~df["time_s"].duplicated(keep="last")]  # the stop state is recorded twice at one time
    phase = df["phase"].map(PHASE_NAMES).to_numpy(dtype=object)
    return CompressionCurve(str(path), df["time_s"].to_numpy(float), df["displacement_m"].to_numpy(float),
                            df["force_N"].to_numpy(float), phase, "column")


def bending_curve(path: Path) -> BendingCurve:
    """bending.csv of a bending run: displacement_m (loading pin travel, m), stress_Pa."""
    df = pd.read_csv(path)
    for c in ("displacement_m", "stress_Pa"):
        if c not in df.columns:
            raise UserError(f"{path}: missing column '{c}'; not a bending.csv of demcal bending")
    return BendingCurve(str(path), df["displacement_m"].to_numpy(float), df["stress_Pa"].to_numpy(float))


def load_bending_run(folder: Path) -> BendingRun:
    folder = Path(folder)
    res = _result(folder)
    strength = res.get("bending_strength_Pa")
    if not isinstance(strength, (int, float)) or not math.isfinite(strength):
        raise UserError(f"{folder / 'result.json'}: no finite bending_strength_Pa; not a bending result")
    return BendingRun(str(folder), res.get("seed"), res.get("profile"), float(strength),
                      compression_curve(folder / "compression.csv"), bending_curve(folder / "bending.csv"))

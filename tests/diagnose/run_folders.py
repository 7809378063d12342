"""Synthetic run folders laid out as `demcal repose --out DIR` and `demcal bending --out DIR` write
them (no YADE): a sphere cone of known slope as particles.csv, the synthetic curves of
tests.diagnose.synthetic as compression.csv (with the YADE script's phase names) and bending.csv."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from tests.diagnose import synthetic as syn
from tests.imaging.synthetic import sphere_cone
from demcal.sim.yade_runner import code_identity

RADIUS = 0.002  # m
BASE_RADIUS = 0.05  # m: ~1,600 spheres, quick to render
LEVELS = {"X6": 0.044, "X9": 0.54}


def cone(angle_deg: float, seed: int) -> pd.DataFrame:
    df = sphere_cone(angle_deg, base_radius=BASE_RADIUS, radius=RADIUS, seed=seed, rolled_out=40)
    return df


def params(seed: int, levels=None) -> dict:
    return {"seed": seed, "profile": "tiny", "factor_levels": dict(levels or LEVELS)}


def write_repose_run(folder: Path, *, seed: int, cone_deg: float = 37.0, angle_deg: float | None = None,
                     levels=None) -> Path:
    """particles.csv of a cone of slope cone_deg; result.json's angle_deg (default: the cone's)."""
    folder = Path(folder)
    (folder / "yade").mkdir(parents=True, exist_ok=True)
    df = cone(cone_deg, seed)
    out = pd.DataFrame({"id": np.arange(len(df)), "x": df["x"], "y": df["y"], "z": df["z"], "radius": df["radius"],
                        "material": "RRS", "clump_id": -1})
    out.to_csv(folder / "yade" / "particles.csv", index=False)
    angle = cone_deg if angle_deg is None else angle_deg
    (folder / "result.json").write_text(json.dumps({"angle_deg": angle, "angle_image_deg": angle, "seed": seed,
                                                    "profile": "tiny", "parameters": params(seed, levels),
                                                    "simulation": {"code": code_identity()}}))
    return folder


def yade_compression_table(rng) -> pd.DataFrame:
    """A synthetic press-hold-unload curve as bending.py writes it: 'compress' for the press, and a
    'bonded-hold' stretch (the rebuilt scene: ram still, force jumped) between hold and unload."""
    c = syn.compression(rng, n=120)
    ph = np.where(c.phase == "press", "compress", c.phase)
    df = pd.DataFrame({"time_s": c.time_s, "displacement_m": c.displacement_m, "force_N": c.force_N, "phase": ph})
    hold, unload = df[df.phase == "hold"], df[df.phase != "hold"]
    t_end, d_end, f_end = hold.time_s.iloc[-1], hold.displacement_m.iloc[-1], hold.force_N.iloc[-1]
    bonded = pd.DataFrame({"time_s": t_end + np.linspace(0.01, 0.05, 5), "displacement_m": d_end,
                           "force_N": 0.7 * f_end, "phase": "bonded-hold"})
    press_hold = df[df.phase != "unload"]
    return pd.concat([press_hold, bonded, unload[unload.phase == "unload"].assign(time_s=lambda x: x.time_s + 0.06)],
                     ignore_index=True)


def write_bending_run(folder: Path, *, seed: int, levels=None) -> Path:
    folder = Path(folder)
    (folder / "yade").mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    yade_compression_table(rng).to_csv(folder / "compression.csv", index=False)
    b = syn.bending(rng)
    pd.DataFrame({"displacement_m": b.displacement_m, "stress_Pa": b.stress_Pa, "force_N": b.stress_Pa * 1e-3,
                  "stress_raw_Pa": b.stress_Pa, "support_force_N": b.stress_Pa * 1e-3}).to_csv(
        folder / "bending.csv", index=False)
    (folder / "result.json").write_text(json.dumps({"bending_strength_Pa": float(b.stress_Pa.max()), "seed": seed,
                                                    "profile": "tiny", "parameters": params(seed, levels),
                                                    "simulation": {"code": code_identity()}}))
    return folder

"""A fake simulator for demcal twin (no YADE) with a known, linear response: run folders laid out as
demcal repose / demcal bending write them, whose headline numbers follow

    angle = 30 + 40 (X9 - 0.5) + 10 e + seed noise (sd 2 deg, the same with and without the mechanism)
    peak  = 51 kPa x (force_factor / 0.033) x (1 + 0.3 e) x seed factor (sd 5 %)

e = the hidden mechanism's strength, read back from the run parameters (0 without it); a small
independent jitter (0.1 deg, 0.3 %) makes the paired gap's standard error non-zero."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from demcal.diagnose import twin_setting as ts
from tests.diagnose import synthetic as syn
from tests.diagnose.run_folders import cone
from demcal.sim.yade_runner import code_identity

CALLS: list[tuple[str, int]] = []


def effect(params: dict) -> float:
    """The strength of the candidate mechanism in the run parameters (the largest, 0 if none)."""
    out = 0.0
    for m in params["contact_model"]["mechanisms"]:
        if m["name"] in ts.MAIN:
            main = ts.MAIN[m["name"]]
            v = m.get(main.parameter, main.off)
            v = next(iter(v.values()), main.off) if isinstance(v, dict) else float(v)
            out = max(out, (v - main.off) / (ts.documented_range(m["name"])[1] - main.off))
    return out


def _jitter(seed: int, *values) -> float:
    return float(np.random.default_rng([seed, *[int(abs(v) * 1e6) for v in values]]).normal())


def fake_repose(cfg, profile, seed, levels, folder):
    from demcal.sim.repose_params import repose_params
    CALLS.append(("repose", seed))
    params = repose_params(cfg, profile, seed, levels)
    x9 = params["factor_levels"]["X9"]
    angle = 30 + 40 * (x9 - 0.5) + 10 * effect(params) + 2 * np.random.default_rng(seed).normal() \
        + 0.1 * _jitter(seed, x9)
    folder = Path(folder)
    (folder / "yade").mkdir(parents=True, exist_ok=True)
    df = cone(angle, seed)
    df.to_csv(folder / "yade" / "particles.csv", index=False)
    (folder / "result.json").write_text(json.dumps({"angle_deg": angle, "angle_image_deg": angle, "seed": seed,
                                                    "profile": profile, "parameters": params,
                                                    "simulation": {"code": code_identity()}}))


def sim_clock_compression(rng, press_clock: float, hold_clock: float) -> pd.DataFrame:
    """The synthetic lab-clock curve put on a simulation's clock, with the YADE phase names."""
    c = syn.compression(rng, n=120)
    t = np.asarray(c.time_s, float)
    ph = np.asarray(c.phase)
    t_end_press = t[ph == "press"][-1]
    t_end_hold = t[ph == "hold"][-1]
    ts_ = np.where(ph == "press", t / press_clock,
                   np.where(ph == "hold", t_end_press / press_clock + (t - t_end_press) / hold_clock,
                            t_end_press / press_clock + (t_end_hold - t_end_press) / hold_clock
                            + (t - t_end_hold) / press_clock))
    return pd.DataFrame({"time_s": ts_, "displacement_m": c.displacement_m, "force_N": c.force_N,
                         "phase": np.where(ph == "press", "compress", ph)})


def fake_bending(cfg, profile, seed, levels, folder):
    from demcal.sim.bending_params import bending_params
    CALLS.append(("bending", seed))
    params = bending_params(cfg, profile, seed, levels)
    bonds = next(m for m in params["contact_model"]["mechanisms"] if m["name"] == "compaction_bonds")
    e = effect(params)
    scale = (bonds["force_factor"] / 0.033) * (1 + 0.3 * e) * np.random.default_rng(seed).normal(1.0, 0.05) \
        * (1 + 0.003 * _jitter(seed, bonds["force_factor"]))
    rng = np.random.default_rng(seed)
    b = params["bending"]
    folder = Path(folder)
    (folder / "yade").mkdir(parents=True, exist_ok=True)
    sim_clock_compression(rng, b["ram_speed"] / float(cfg["bending_test"]["ram_speed"]),
                          b["lab_hold_time"] / b["hold_time"]).to_csv(folder / "compression.csv", index=False)
    bc = syn.bending(rng)
    stress = bc.stress_Pa * scale
    pd.DataFrame({"displacement_m": bc.displacement_m, "stress_Pa": stress, "force_N": stress * 1e-3}).to_csv(
        folder / "bending.csv", index=False)
    (folder / "result.json").write_text(json.dumps({"bending_strength_Pa": float(stress.max()), "seed": seed,
                                                    "profile": profile, "parameters": params,
                                                    "simulation": {"code": code_identity()}}))


def fake_simulate(kind: str):
    return fake_repose if kind == "repose" else fake_bending


def no_simulation(kind: str):
    raise AssertionError(f"a {kind} simulation was started")

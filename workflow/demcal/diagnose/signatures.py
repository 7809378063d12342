"""Mechanism signatures: which segments a mechanism moves, which way and how far per unit of its
parameter, against the seed noise.

For each mechanism, its stated SETTING is added to the study config and the tests it can act on
are simulated at the same seeds as the baseline (common random numbers: the paired difference
with - without cancels the packing). Runs go to DIR/runs/KIND/LABEL-KEY/KIND/seed_S
(demcal.diagnose.simulate.plan adds the last two), the signature to
DIR/signatures/MECHANISM-KIND-KEY.json; KEY hashes the physics fingerprint of the config, the profile,
the levels and the setting (and, for a signature, the seeds), so a second call with the same inputs reads its cache and runs nothing.
"""
from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from demcal.config.fingerprint import bending_physics_hash, physics_hash, text_hash


@dataclass(frozen=True)
class Setting:
    entry: dict  # the contact.mechanisms entry switched on
    parameter: str  # the parameter the per-unit effect is taken against
    off: float  # its value with the mechanism off (the baseline)
    on: float  # its value in `entry`
    tests: tuple[str, ...]  # the tests it can act on
    why: str


# Stated settings, all inside the schema's x-range. Chosen to show an effect without the column
# failure seen at the capillary wet end (moisture 0.07, share 0.3: piles stood as columns).
SETTINGS = {
    "particle_shape": Setting({"name": "particle_shape", "aspect_ratio": {"RRS": 2.0}}, "aspect_ratio.RRS", 1.0, 2.0,
                              ("repose", "bending"), "RRS spheres -> 3-sphere rods of length/width 2 (RHB keeps its husk)"),
    "agglomerates": Setting({"name": "agglomerates", "lump_size": 6, "lump_fraction": 0.4, "bond_strength": 0.1},
                            "lump_fraction", 0.0, 0.4, ("repose", "bending"),
                            "40 % of the particles in lumps of 6 with 0.1 N bonds (the top of the share and bond "
                            "ranges): 30 % lumps of 4 moved the pile within seed noise (2026-12-16), lumps of 10 did "
                            "not fit the tiny mat mould (2026-12-21); the defaults' 10 mN bonds broke in the pour"),
    "consolidation_adhesion": Setting({"name": "consolidation_adhesion", "growth": 200.0, "cap": 0.05}, "growth", 0.0, 200.0,
                                      ("repose", "bending"), "the top of both ranges (growth 50 N/m, cap 0.01 N moved "
                                      "nothing beyond seed noise, 2026-12-16)"),
    "capillary_bridges": Setting({"name": "capillary_bridges", "moisture_content": 0.06, "mobile_liquid_share": 0.05},
                                 "mobile_liquid_share", 0.0, 0.05, ("repose", "bending"),
                                 "schema defaults; the wet end (0.07, 0.3) stands as a column"),
    "hold_relaxation": Setting({"name": "hold_relaxation", "alpha": 0.3, "tau": 10.0}, "alpha", 0.0, 0.3, ("bending",),
                               "schema defaults; a repose test has no hold"),
    "compaction_bonds": Setting({"name": "compaction_bonds", "strength_scale": 2.0}, "strength_scale", 1.0, 2.0,
                                ("bending",), "bonds exist only in the mat's bonded phase"),
}


# The documented direction of each mechanism on the segments it should move, from its physics
# alone (written before these settings were measured; docs/mechanisms.md, "Signatures"): +1 the
# segment rises with the mechanism on, -1 it falls. A segment not listed has no stated direction.
EXPECTED = {
    "particle_shape": {("pile", "repose angle"): (+1, "rods interlock and roll less than spheres: a steeper pile")},
    "agglomerates": {("pile", "repose angle"): (+1, "bonded lumps act as large rough cohesive grains"),
                     ("pile", "roughness"): (+1, "lumps stand out of the free surface")},
    "consolidation_adhesion": {("pile", "repose angle"): (+1, "pull-off grows at contacts pressed in the pile"),
                               ("bending", "peak"): (+1, "the mat's bonds take the consolidated pull-offs")},
    "capillary_bridges": {("pile", "repose angle"): (+1, "liquid bridges add cohesion between grains"),
                          ("pile", "crest"): (+1, "a cohesive pile keeps a higher crest")},
    "hold_relaxation": {("compression", "force decay during the hold"): (+1, "contacts relax at constant ram position"),
                        ("bending", "peak"): (-1, "bonds form from the relaxed, lower end-of-hold forces")},
    "compaction_bonds": {("bending", "peak"): (+1, "stronger bonds break at a higher stress")},
}


def expectation_rows(rows: list[dict], threshold: float = 2.0) -> list[dict]:
    """Measured signature rows against EXPECTED: one row per documented (mechanism, segment)
    with the measured difference, z and a verdict: 'agrees' / 'opposite', 'beyond noise' when
    |z| > threshold, else 'within noise'; 'not measured' when the rows lack it."""
    by_key = {(r["mechanism"], r["test"], r["segment"]): r for r in rows}
    mechs = list(dict.fromkeys(r["mechanism"] for r in rows))
    out = []
    for m in mechs:
        for (test, seg), (sign, why) in EXPECTED.get(m, {}).items():
            r = by_key.get((m, test, seg))
            row = {"mechanism": m, "test": test, "segment": seg, "expected": "rises" if sign > 0 else "falls",
                   "why": why}
            if r is None or not np.isfinite(r["difference"]):
                out.append({**row, "difference": float("nan"), "z": float("nan"), "verdict": "not measured"})
                continue
            way = "agrees" if np.sign(r["difference"]) == sign else "opposite"
            size = "beyond noise" if abs(r["z"]) > threshold else "within noise"
            out.append({**row, "difference": r["difference"], "z": r["z"], "verdict": f"{way}, {size}"})
    return out


def mechanism_config(cfg: dict, entry: dict | None) -> dict:
    """The study config with one more contact mechanism (validated: the schema fills its defaults)."""
    if entry is None:
        return cfg
    from demcal.config.load import validate_config
    out = copy.deepcopy(cfg)
    names = [m if isinstance(m, str) else m["name"] for m in out["contact"]["mechanisms"]]
    if entry["name"] in names:
        out["contact"]["mechanisms"][names.index(entry["name"])] = copy.deepcopy(entry)
    else:
        out["contact"]["mechanisms"].append(copy.deepcopy(entry))
    return validate_config(out, source=f"mechanism {entry['name']}")


def key(kind: str, cfg: dict, profile: str, levels: dict, entry: dict | None) -> str:
    fp = physics_hash(cfg, profile) if kind == "repose" else bending_physics_hash(cfg, profile)
    return text_hash(json.dumps({"fingerprint": fp, "profile": profile, "levels": levels, "setting": entry},
                                sort_keys=True, default=str))


def run_cache(out: Path, kind: str, label: str, cfg: dict, profile: str, levels: dict, entry: dict | None) -> Path:
    return Path(out) / "runs" / kind / f"{label}-{key(kind, cfg, profile, levels, entry)}"


# ---- arithmetic: one segment, paired seeds ----------------------------------------------------

def effect(off: np.ndarray, on: np.ndarray, d_param: float, step: float = 0.0) -> dict:
    """Paired signature of one segment. off[i], on[i]: the same seed without and with the mechanism.
    noise = sd of the baseline over seeds (what a single run scatters by); z = mean difference /
    noise; t = mean difference / its standard error (the paired test); per_unit = mean / d_param.
    step: the values' sampling resolution (0 = continuous): noise is at least step / sqrt(12) and
    the mean difference's se at least sqrt(2) times that (the seeds of a side share one sampling
    grid, so their rounding does not average out; demcal.diagnose.noise)."""
    off, on = np.asarray(off, float), np.asarray(on, float)
    if off.shape != on.shape or off.size < 2:
        raise ValueError(f"paired seeds needed (>= 2 of each, same count); got {off.size} and {on.size}")
    d = on - off
    mean = float(d.mean())
    if abs(mean) <= 1e-12 * np.abs(np.concatenate([off, on])).max(initial=0.0):
        mean = 0.0  # below the values' float resolution (the same run rounded differently), not an effect
    floor = step / np.sqrt(12.0)
    se = float(max(d.std(ddof=1) / np.sqrt(d.size), np.sqrt(2.0) * floor))  # shared rounding: not / sqrt(n)
    noise = float(max(off.std(ddof=1), floor))
    def ratio(a, b):
        if not (np.isfinite(a) and np.isfinite(b)):
            return float("nan")  # a seed without a value (e.g. a pile that stood as a column has no flank)
        return float(a / b) if b > 0 else (0.0 if a == 0 else float(np.copysign(np.inf, a)))
    return {"n": int(d.size), "off_mean": float(off.mean()), "on_mean": float(on.mean()), "difference": mean,
            "se": se, "noise": noise, "z": ratio(mean, noise), "t": ratio(mean, se),
            "per_unit": mean / d_param if d_param else float("nan")}


def direction(row: dict, up: str, down: str, threshold: float = 2.0) -> str:
    """Plain words: the way the segment moves, and whether that beats the seed noise."""
    if not np.isfinite(row["difference"]):
        return "not measured (a seed has no value)"
    if row["difference"] == 0:
        return "unchanged"
    way = up if row["difference"] > 0 else down
    return way if abs(row["z"]) > threshold else f"{way}, within seed noise"


# ---- segments of paired runs ------------------------------------------------------------------

def segments_of(kind: str, off_folders: list[Path], on_folders: list[Path]):
    """The diagnosis' segments with the baseline as 'sim' and the mechanism as 'rec' (bands and
    grids come from the baseline, so both sides are cut at the same places)."""
    from demcal.diagnose.segments import Segment
    from demcal.diagnose.simulated import default_pixel_size_m, load_bending_run, load_repose_run
    if kind == "repose":
        from demcal.diagnose.pile import pile_segments
        from demcal.measure.particles import load_particles
        # one pixel size for both sides: a reshaped material must not change the camera
        px = default_pixel_size_m(load_particles(Path(off_folders[0]) / "yade" / "particles.csv"))
        off = [load_repose_run(f, pixel_size_m=px) for f in off_folders]
        on = [load_repose_run(f, pixel_size_m=px) for f in on_folders]
        segs = pile_segments([r.profile for r in off], [r.profile for r in on])
        return segs + [Segment("pile", "repose angle", "angle of repose (geometric)", "deg",
                               np.array([r.angle_deg for r in off]), np.array([r.angle_deg for r in on]))]
    from demcal.diagnose.bending import bending_segments
    from demcal.diagnose.compression import compression_segments
    off = [load_bending_run(f) for f in off_folders]
    on = [load_bending_run(f) for f in on_folders]
    return (compression_segments([b.compression for b in off], [b.compression for b in on])
            + bending_segments([b.bending for b in off], [b.bending for b in on]))


def signature_rows(mechanism: str, kind: str, off_folders, on_folders) -> list[dict]:
    st = SETTINGS[mechanism]
    rows = []
    for seg in segments_of(kind, off_folders, on_folders):
        row = {"mechanism": mechanism, "test": seg.test, "segment": seg.name, "unit": seg.unit,
               "parameter": st.parameter, "parameter_change": st.on - st.off,
               **effect(seg.sim, seg.rec, st.on - st.off, max(seg.sim_step, seg.rec_step))}
        row["direction"] = direction(row, seg.up, seg.down)
        rows.append(row)
    return rows


# ---- the cached measurement -------------------------------------------------------------------

# the arithmetic of a signature from its runs (segments, `effect`): part of a signature file's
# key, so a change to it recomputes the rows from the cached runs instead of reusing old rows
# (2: springback interpolated and the resolution floor, 2026-12-21)
ARITHMETIC = 2


def signature_file(out: Path, mechanism: str, kind: str, base_cfg: dict, profile: str, levels: dict, seed_list) -> Path:
    """DIR/signatures/MECHANISM-KIND-KEY.json; KEY: both sides' run keys, the seeds, ARITHMETIC and the
    simulation code's identity (rows from runs of other code are not reused; their runs are
    refused by demcal.diagnose.simulate.cached)."""
    from demcal.sim.yade_runner import code_identity
    st = SETTINGS[mechanism]
    cfg = mechanism_config(base_cfg, st.entry)
    k = text_hash(json.dumps([key(kind, base_cfg, profile, levels, None), key(kind, cfg, profile, levels, st.entry),
                              list(seed_list), ARITHMETIC, code_identity()]))
    return Path(out) / "signatures" / f"{mechanism}-{kind}-{k}.json"


def _wall_s(folder: Path) -> float | None:
    """Wall seconds of a run (its result.json); YADE runs one thread, so CPU seconds <= this."""
    return json.loads((Path(folder) / "result.json").read_text()).get("wall_time_s")


def wall_seconds(out: Path, mechanism: str, kind: str, base_cfg, profile, levels, seed_list) -> dict:
    """{'off': [...], 'on': [...]} wall seconds of the runs behind a cached signature."""
    path = signature_file(out, mechanism, kind, base_cfg, profile, levels, seed_list)
    return json.loads(path.read_text()).get("wall_s", {}) if path.is_file() else {}


def batches(mechanism: str, base_cfg: dict, profile: str, levels: dict, seed_list, out: Path, *, tests=None):
    """{kind: [(plan, cfg, levels)] for the off and on sides} of each test whose signature is not
    cached yet (cache folders checked here: refusals come before any run)."""
    from demcal.diagnose.simulate import plan
    st = SETTINGS[mechanism]
    cfg = mechanism_config(base_cfg, st.entry)
    todo = {}
    for kind in [t for t in st.tests if tests is None or t in tests]:
        if signature_file(out, mechanism, kind, base_cfg, profile, levels, seed_list).is_file():
            continue
        todo[kind] = [(plan([kind], c, profile, list(seed_list), levels, run_cache(out, kind, label, c, profile, levels, e)),
                       c, levels) for label, c, e in (("off", base_cfg, None), (mechanism, cfg, st.entry))]
    return todo


def measure(mechanism: str, base_cfg: dict, profile: str, levels: dict, seed_list, out: Path, *,
            tests=None, simulate: bool = True, log=print, jobs: int = 1, simulator=None) -> list[dict]:
    """The signature rows of one mechanism on each test it acts on (or those of `tests`): read from
    DIR/signatures when cached, else measured from its runs, which are simulated when missing
    (without `simulate`, a test whose runs are not all there is left out). jobs: runs at a time;
    simulator: demcal.diagnose.simulate.ensure_runs' `simulate` (a fake in tests)."""
    from demcal.diagnose.simulate import ensure_batches
    from demcal.files import write_json_atomic
    st = SETTINGS[mechanism]
    todo = batches(mechanism, base_cfg, profile, levels, seed_list, out, tests=tests)
    rows = []
    for kind in [t for t in st.tests if tests is None or t in tests]:
        path = signature_file(out, mechanism, kind, base_cfg, profile, levels, seed_list)
        if kind not in todo:
            log(f"{mechanism} {kind}: cached in {path}")
            rows += json.loads(path.read_text())["rows"]
            continue
        if not simulate and not all(cached for p, _, _ in todo[kind] for *_, cached in p):
            log(f"{mechanism} {kind}: runs missing, left out (no simulation asked for)")
            continue
        sides = [b[kind] for b in ensure_batches(todo[kind], profile, log=log, jobs=jobs, simulate=simulator)]
        new = signature_rows(mechanism, kind, *sides)
        path.parent.mkdir(parents=True, exist_ok=True)
        write_json_atomic(path, {"mechanism": mechanism, "test": kind, "setting": st.entry, "parameter": st.parameter,
                                 "off": st.off, "on": st.on, "why": st.why, "profile": profile, "levels": levels,
                                 "seeds": list(seed_list), "runs": {"off": [str(f) for f in sides[0]],
                                                                    "on": [str(f) for f in sides[1]]},
                                 "wall_s": {"off": [_wall_s(f) for f in sides[0]], "on": [_wall_s(f) for f in sides[1]]},
                                 "rows": new})
        rows += new
    return rows

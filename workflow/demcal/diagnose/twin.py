"""Concealed-effect twins: a recordings folder made in YADE from a model with a hidden mechanism,
measured as a lab would measure it, whose headline numbers still match the un-modified model.

1. the mechanism at strength S (twin_setting: one main parameter, off -> top of its documented range);
2. concealment (conceal.secant_conceal), on paired seeds against the baseline: the RRS-RRS surface
   energy X9 until the mean repose angle matches, then, at that X9, the compaction bonds'
   `bending_test.bonds.force_factor` until the bending peak matches;
3. the recorded replicates at the re-tuned setting: piles photographed by the camera, mats logged
   by the load cell (instruments);
4. DIR gets only what a lab would hand over; the truth (mechanism, setting, re-tuned values,
   seeds, concealment record) goes to the truth file, the runs and the overlay to the work folder.

Seeds: block 20000 + 100 N for --seed N (piles +0.., mats +30.., concealment +60..): apart from the
calibration's (1.., 5001..) and the diagnosis' (101..), so nothing is judged on its own packings.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from demcal.config.fingerprint import text_hash
from demcal.diagnose import twin_setting as ts
from demcal.errors import UserError
from demcal.files import write_json_atomic

TWIN_SEED_BASE, SEED_BLOCK, MAX_TWIN_SEED, MAX_COUNT = 20000, 100, 999, 30
OFFSETS = {"piles": 0, "mats": 30, "conceal": 60}
ANGLE_FACTOR = "X9"  # RRS-RRS surface energy: the calibration's most significant factor
ANGLE_PRIOR_SLOPE = 30.0  # deg per J/m2: first step only (a stated guess; the secant takes over)
ANGLE_FLOOR_DEG = 0.5  # concealed at |gap| <= max(se, this)
PEAK_FLOOR_SHARE = 0.02  # of the baseline peak
FORCE_FACTOR_SPAN = 4.0  # force_factor kept within [/4, x4] of the calibrated
OUT_PATTERNS = ("recordings.yaml", "pile_*.jpg", "pile_*.png", "compression_*.csv", "bending_*.csv")
CAMERAS = ("lab", "ideal")


@dataclass
class TwinOptions:
    config: Path | None
    profile: str
    mechanism: str
    strength: float
    seed: int
    out: Path
    truth: Path
    levels: Path | None
    piles: int = 5
    mats: int = 3
    bending: bool = True
    conceal: bool = True
    conceal_seeds: int = 2
    max_steps: int = 4
    mm_per_px: float = 0.25
    lab_dt_s: float = 0.1  # a 10 Hz logger
    load_noise: float = 0.005  # of the curve's peak
    camera: str = "lab"  # lab: tilt, uneven light, JPEG (instruments.py); ideal: the rendered picture as PNG
    displacement_offset_m: float = 0.0  # a crosshead zero error, added to every logged displacement
    work: Path | None = None
    jobs: int = 1  # runs at a time


@dataclass
class Prepared:
    cfg: dict
    base_config: Path
    levels: dict
    entry: dict | None
    pairs: dict | None  # an out-of-library effect's pair changes (twin_setting.OUTSIDE)
    work: Path
    seeds: dict
    kinds: tuple


def twin_seeds(seed: int, piles: int, mats: int, conceal: int) -> dict[str, list[int]]:
    block = TWIN_SEED_BASE + SEED_BLOCK * seed
    return {k: [block + OFFSETS[k] + i for i in range(n)]
            for k, n in (("piles", piles), ("mats", mats), ("conceal", conceal))}


def _inside(path: Path, folder: Path) -> bool:
    return Path(path).resolve().is_relative_to(Path(folder).resolve())


def _check_out(out: Path) -> None:
    """DIR may be new, or hold only what a twin writes (a rerun replaces it)."""
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out}: exists and is not a folder")
    if out.is_dir():
        ours = {p for pat in OUT_PATTERNS for p in out.glob(pat)}
        other = sorted(p.name for p in out.iterdir() if p not in ours)
        if other:
            raise UserError(f"--out {out}: holds {other[0]}, which a twin does not write; give a new or empty folder")


def prepare(o: TwinOptions) -> Prepared:
    """Every refusal, before any simulation: a UserError naming the option."""
    from demcal.config import load_config
    from demcal.paths import DEFAULT_CONFIG
    from demcal.sim.bending_params import bending_profile
    from demcal.sim.options import levels_file
    from demcal.sim.scaling import resolved_profile
    ts.check_choice(o.mechanism, o.strength)
    if o.levels is None:
        raise UserError("--levels is required: the calibrated baseline levels (JSON with a 'calibrated' mapping, "
                        "e.g. docs/measurements/2026-12-16-locate/levels.json)")
    if not isinstance(o.seed, int) or not 0 <= o.seed <= MAX_TWIN_SEED:
        raise UserError(f"--seed {o.seed}: give an integer 0-{MAX_TWIN_SEED} (it picks the twin's seed block)")
    for opt, n, least in (("--piles", o.piles, 2), ("--mats", o.mats, 2), ("--conceal-seeds", o.conceal_seeds, 2)):
        if not least <= n <= MAX_COUNT and not (opt == "--piles" and n == 0 and o.bending):
            raise UserError(f"{opt} {n}: give {least}-{MAX_COUNT} (replicates need a spread)"
                            + ("; or --piles 0 for a lab that pressed mats only" if opt == "--piles" else ""))
    if o.max_steps < 1:
        raise UserError(f"--max-steps {o.max_steps}: give at least 1")
    for opt, v in (("--mm-per-px", o.mm_per_px), ("--lab-dt", o.lab_dt_s)):
        if not v > 0:
            raise UserError(f"{opt} {v}: must be positive")
    if o.camera not in CAMERAS:
        raise UserError(f"--camera {o.camera!r}: give one of {', '.join(CAMERAS)}")
    if not abs(o.displacement_offset_m) < 1e-3:
        raise UserError(f"--displacement-offset {o.displacement_offset_m}: give a small zero error in m (|x| < 1 mm)")
    if not 0 <= o.load_noise < 0.2:
        raise UserError(f"--load-noise {o.load_noise}: give a share of the peak in [0, 0.2)")
    out, truth = Path(o.out), Path(o.truth)
    if _inside(truth, out):
        raise UserError(f"--truth {truth}: inside --out {out}; the truth must stay out of the recordings folder")
    _check_out(out)
    work = Path(o.work) if o.work else truth.with_name(truth.stem + "_work")
    if _inside(work, out):
        raise UserError(f"--work {work}: inside --out {out}; the runs name the mechanism")
    base_config = Path(o.config or DEFAULT_CONFIG)
    cfg = load_config(base_config)
    levels = levels_file(o.levels)
    resolved_profile(cfg, o.profile)  # an unknown profile is refused here
    kinds = ("repose", "bending") if o.bending else ("repose",)
    if o.bending:
        bending_profile(cfg, o.profile)
    entry = ts.mechanism_entry(o.mechanism, o.strength, cfg)
    pairs = ts.outside_pairs(o.mechanism, o.strength, cfg)
    ts.merged_config(cfg, ts.overlay(base_config, cfg, entry, pairs=pairs))  # the setting must pass the schema
    if o.conceal and (entry is not None or pairs is not None) and ANGLE_FACTOR not in cfg.get("factors", {}):
        raise UserError(f"--config {base_config}: no factor {ANGLE_FACTOR} to re-tune the angle with; "
                        "give --no-conceal or a study with it")
    seeds = twin_seeds(o.seed, o.piles, o.mats, o.conceal_seeds)
    return Prepared(cfg, base_config, levels, entry, pairs, work, seeds, kinds)


class Runs:
    """Cached runs of one setting in WORK/runs/<label>-<key>/<kind>/seed_S; key: the run parameters
    less the seed, so a changed config or level gets its own folder and a rerun reuses its runs."""

    def __init__(self, work: Path, profile: str, log, simulate=None, jobs: int = 1):
        self.work, self.profile, self.log, self.simulate, self.jobs = Path(work), profile, log, simulate, jobs

    def folders(self, kind: str, cfg: dict, levels: dict, seeds: list[int], label: str) -> list[Path]:
        from demcal.diagnose.simulate import _params, ensure_runs, plan
        params = {k: v for k, v in _params(kind, cfg, self.profile, 0, levels).items() if k != "seed"}
        key = text_hash(json.dumps(params, sort_keys=True, default=str))
        cache = self.work / "runs" / f"{label}-{key}"
        todo = plan([kind], cfg, self.profile, seeds, levels, cache)
        return ensure_runs(todo, cfg, self.profile, levels, log=self.log, simulate=self.simulate,
                           jobs=self.jobs)[kind]


def headline(kind: str, folders: list[Path]) -> np.ndarray:
    """Mean repose angle (deg) or bending peak (Pa) per run: the numbers the paper compared."""
    key = "angle_deg" if kind == "repose" else "bending_strength_Pa"
    return np.array([float(json.loads((Path(f) / "result.json").read_text())[key]) for f in folders])


def paired_gap(twin: np.ndarray, base: np.ndarray) -> tuple[float, float]:
    d = np.asarray(twin, float) - np.asarray(base, float)
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size)) if d.size > 1 else float("nan")


def summary_of(values) -> dict:
    v = np.asarray(values, float)
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else None, "n": int(v.size),
            "values": [float(x) for x in v]}


def conceal(o: TwinOptions, p: Prepared, runs: Runs, log) -> tuple[dict, float, dict]:
    """(re-tuned levels, re-tuned force_factor, concealment record) by the two secant loops."""
    from demcal.diagnose.conceal import secant_conceal
    levels, cfg = dict(p.levels), p.cfg
    ff0 = float(cfg["bending_test"]["bonds"]["force_factor"])
    record: dict = {}
    if not o.conceal or (p.entry is None and p.pairs is None):
        why = "--no-conceal" if not o.conceal else "the baseline model: nothing to conceal"
        return levels, ff0, {"done": False, "why": why}
    s = p.seeds["conceal"]
    twin_cfg = ts.merged_config(cfg, ts.overlay(p.base_config, cfg, p.entry, pairs=p.pairs))
    if o.piles == 0:
        record["angle"] = {"done": False, "why": "--piles 0: no pile recorded, no angle to conceal"}
        return _conceal_peak(o, p, runs, log, levels, record)
    if "repose" not in acts_on(o.mechanism):
        # nothing to hide: paired piles differ only by the pour's chaos (a changed engine list), and a
        # secant on 2 seeds of chaos walks X9 to a bound (seen 2026-12-16 with hold_relaxation: 0.544 -> 0.7)
        record["angle"] = {"done": False, "why": f"{o.mechanism} does not act on the repose test: nothing to conceal"}
        return _conceal_peak(o, p, runs, log, levels, record)
    f = cfg["factors"][ANGLE_FACTOR]
    x0 = float(levels.get(ANGLE_FACTOR, cfg["contact"]["pairs"][f["pair"]][f["parameter"]]))
    base_angle = headline("repose", runs.folders("repose", cfg, levels, s, "baseline"))

    def angle_gap(x):
        lv = {**levels, ANGLE_FACTOR: x}
        return paired_gap(headline("repose", runs.folders("repose", twin_cfg, lv, s, "twin")), base_angle)

    log(f"concealing the mean repose angle with {ANGLE_FACTOR} (baseline {base_angle.mean():.2f} deg over seeds "
        f"{s[0]}..{s[-1]})")
    ang = secant_conceal(ANGLE_FACTOR, angle_gap, x0, prior_slope=ANGLE_PRIOR_SLOPE,
                         bounds=(float(f["low"]), float(f["high"])), floor=ANGLE_FLOOR_DEG,
                         max_steps=o.max_steps, log=log)
    levels[ANGLE_FACTOR] = ang.x
    record["angle"] = {**ang.to_dict(), "baseline": summary_of(base_angle), "unit": "deg",
                       "prior_slope_per_unit": ANGLE_PRIOR_SLOPE, "floor": ANGLE_FLOOR_DEG}
    return _conceal_peak(o, p, runs, log, levels, record)


def acts_on(mechanism: str) -> tuple[str, ...]:
    """The tests a mechanism can change (its signature's tests, demcal.diagnose.signatures; an
    out-of-library wall change acts on both)."""
    from demcal.diagnose.signatures import SETTINGS
    return SETTINGS[mechanism].tests if mechanism in SETTINGS else ("repose", "bending")


def _conceal_peak(o: TwinOptions, p: Prepared, runs: Runs, log, levels: dict, record: dict):
    from demcal.diagnose.conceal import secant_conceal
    cfg, s = p.cfg, p.seeds["conceal"]
    ff0 = float(cfg["bending_test"]["bonds"]["force_factor"])
    if "bending" not in p.kinds:
        record["peak"] = {"done": False, "why": "--no-bending"}
        return levels, ff0, record
    base_peak = headline("bending", runs.folders("bending", cfg, p.levels, s, "baseline"))

    def peak_gap(ff):
        c = ts.merged_config(cfg, ts.overlay(p.base_config, cfg, p.entry, ff, pairs=p.pairs))
        return paired_gap(headline("bending", runs.folders("bending", c, levels, s, "twin")), base_peak)

    log(f"concealing the bending peak with bending_test.bonds.force_factor (baseline {base_peak.mean():.0f} Pa)")
    # the peak is about proportional to the bonds' hold-force share: prior slope peak / force_factor
    peak = secant_conceal("bending_test.bonds.force_factor", peak_gap, ff0, prior_slope=base_peak.mean() / ff0,
                          bounds=(ff0 / FORCE_FACTOR_SPAN, ff0 * FORCE_FACTOR_SPAN),
                          floor=PEAK_FLOOR_SHARE * base_peak.mean(), max_steps=o.max_steps, log=log)
    record["peak"] = {**peak.to_dict(), "baseline": summary_of(base_peak), "unit": "Pa",
                      "prior_slope_per_unit": base_peak.mean() / ff0, "floor": PEAK_FLOOR_SHARE * base_peak.mean()}
    return levels, peak.x, record


MAX_PILE_REPEATS = 5  # failed piles repeated at most this many times (from the seeds after the piles')


def measurable_piles(runs: Runs, cfg: dict, levels: dict, seeds: list[int], mm_per_px: float, log):
    """(the pile runs the camera can measure, the ones repeated): a pile whose photo has no
    descending flank (material lifted with a sticky wall stands as a shell: the wall-adhesion twin,
    2026-12-21) is repeated with the next seed, as a lab repeats a failed test; the diagnosis gets
    the measured photos and a note of how many were repeated."""
    from demcal.diagnose.photograph import rendered_pile
    from demcal.errors import UserError
    good, repeated, nxt = [], [], max(seeds) + 1
    queue = list(seeds)
    while queue:
        for folder in runs.folders("repose", cfg, levels, queue, "twin"):
            try:
                rendered_pile(folder, mm_per_px)
                good.append(folder)
            except UserError as exc:
                repeated.append({"run": str(folder), "why": str(exc)})
                log(f"pile {folder.name} cannot be measured by the camera ({exc}); it will be repeated")
        queue = []
        if len(good) < len(seeds):
            if len(repeated) > MAX_PILE_REPEATS:
                raise UserError(f"{len(repeated)} of the piles cannot be measured from a photo (no descending flank; "
                                f"last: {repeated[-1]['why']}): this setting does not form cones; lower --strength or "
                                "record fewer piles (--piles)")
            queue = list(range(nxt, nxt + len(seeds) - len(good)))
            nxt += len(queue)
            log(f"repeating {len(queue)} pile(s) with seed(s) {', '.join(map(str, queue))}")
    return good, repeated


def write_piles(folders: list[Path], out: Path, mm_per_px: float, rng, camera: str = "lab") -> tuple[list, list, list]:
    """pile_i.jpg per run through the lab camera, or pile_i.png (the rendered picture itself) with
    an ideal one; (photo entries, angles, shots)."""
    import cv2
    from demcal.diagnose.instruments import draw_shot, take_photo
    from demcal.diagnose.photograph import rendered_pile
    photos, angles, shots = [], [], []
    for i, folder in enumerate(folders, 1):
        run, img = rendered_pile(folder, mm_per_px)
        if camera == "ideal":
            name = f"pile_{i}.png"
            cv2.imwrite(str(out / name), img)
            shots.append(None)
        else:
            shot = draw_shot(rng)
            name = f"pile_{i}.jpg"
            (out / name).write_bytes(take_photo(img, shot, rng))
            shots.append(shot.to_dict())
        photos.append({"file": name, "mm_per_px": mm_per_px})  # no floor_row: a tilted photo is levelled
        angles.append(round(run.angle_deg, 2))
    return photos, angles, shots


def write_mats(folders: list[Path], out: Path, cfg: dict, o: TwinOptions, rng) -> tuple[list, list, list]:
    """compression_i.csv and bending_i.csv per run, through the load cell and logger; the strength
    repeat is the peak of the logged curve, as a lab reads it off."""
    from demcal.diagnose.instruments import log_bending, log_compression
    from demcal.diagnose.simulated import load_bending_run
    bt = cfg["bending_test"]
    comp, bend, strengths = [], [], []
    for i, folder in enumerate(folders, 1):
        run = load_bending_run(folder)
        sim = json.loads((Path(folder) / "result.json").read_text())["parameters"]["bending"]
        c = log_compression(run.compression, lab_dt_s=o.lab_dt_s,
                            press_clock=float(sim["ram_speed"]) / float(bt["ram_speed"]),
                            hold_clock=float(sim["lab_hold_time"]) / float(sim["hold_time"]),
                            noise_share=o.load_noise, rng=rng)
        b = log_bending(run.bending, step_m=float(bt["loading_speed"]) * o.lab_dt_s, noise_share=o.load_noise, rng=rng)
        c["displacement_m"] += o.displacement_offset_m
        b["displacement_m"] += o.displacement_offset_m
        comp.append(f"compression_{i}.csv")
        bend.append(f"bending_{i}.csv")
        c.to_csv(out / comp[-1], index=False, float_format="%.8g")
        b.to_csv(out / bend[-1], index=False, float_format="%.8g")
        strengths.append(round(float(b["stress_Pa"].max()), 1))
    return comp, bend, strengths


def recordings_doc(o: TwinOptions, cfg: dict, piles, mats) -> dict:
    """recordings.yaml: what a lab hands over, nothing about the model behind it."""
    photos, angles, _ = piles
    camera = "tilted camera, uneven light, JPEG" if o.camera == "lab" else "ideal camera, PNG"
    notes = (f"{len(photos)} piles photographed at {o.mm_per_px} mm/px ({camera}); "
             "angles are the piles' geometric angles") if photos else "no pile recorded"
    if mats is not None:
        notes += (f"; {len(mats[0])} mats, curves logged at {1 / o.lab_dt_s:g} Hz lab time with load-cell noise of "
                  f"{o.load_noise:.2%} of the peak")
    doc = {"source": f"demcal twin, seed {o.seed}: synthetic recordings simulated in YADE at profile {o.profile}",
           "notes": notes}
    if photos:
        doc["pile"] = {"photos": photos, "angle_deg": {"repeats": angles}}
    if mats is not None:
        comp, bend, strengths = mats
        bt = cfg["bending_test"]
        doc["compression"] = {"settings": {"ram_speed_m_s": float(bt["ram_speed"]), "max_force_N": float(bt["max_force"]),
                                           "hold_time_s": float(bt["hold_time"])}, "curves": comp}
        doc["bending"] = {"strength_Pa": {"repeats": strengths}, "curves": bend}
    return doc


def how_well(record: dict, recorded: dict) -> dict:
    """The recorded headline (its replicates) against the baseline's concealment seeds: what the
    paper's comparison of means would see. Unpaired: other seeds."""
    out = {}
    for name, key in (("angle", "angle_deg"), ("peak", "strength_Pa")):
        base, rec = record.get(name, {}).get("baseline"), recorded.get(key)
        if not base or not rec:
            continue
        se = float(np.sqrt((rec["sd"] or 0) ** 2 / rec["n"] + (base["sd"] or 0) ** 2 / base["n"]))
        diff = rec["mean"] - base["mean"]
        out[name] = {"recorded_mean": rec["mean"], "baseline_mean": base["mean"], "difference": diff, "se": se,
                     "z": diff / se if se > 0 else None}
    return out


def make_twin(o: TwinOptions, *, simulate=None, log=print) -> dict:
    """The twin: DIR (recordings), the truth file, the work folder; returns the truth."""
    from demcal.recordings.load import FILE_NAME, load_recordings
    t0 = time.time()
    p = prepare(o)
    runs = Runs(p.work, o.profile, log, simulate, o.jobs)
    log(f"mechanism hidden, seeds {p.seeds}; runs in {p.work}")
    levels, ff, record = conceal(o, p, runs, log)
    over = ts.overlay(p.base_config, p.cfg, p.entry, ff if o.bending and ff != p.cfg["bending_test"]["bonds"]["force_factor"]
                      else None, pairs=p.pairs)
    twin_cfg = ts.merged_config(p.cfg, over)
    p.work.mkdir(parents=True, exist_ok=True)
    overlay_path = ts.write_overlay(p.work / "overlay.yaml", over, "demcal twin: the hidden model, re-tuned")
    write_json_atomic(p.work / "levels.json", {"source": "demcal twin, re-tuned", "calibrated": levels})
    log("recording: " + " and ".join((["piles"] if o.piles else []) + (["mats"] if o.bending else [])))
    pile_runs, repeated = measurable_piles(runs, twin_cfg, levels, p.seeds["piles"], o.mm_per_px, log) \
        if o.piles else ([], [])
    mat_runs = runs.folders("bending", twin_cfg, levels, p.seeds["mats"], "twin") if o.bending else []
    out = Path(o.out)
    out.mkdir(parents=True, exist_ok=True)
    for pat in OUT_PATTERNS:
        for old in out.glob(pat):
            old.unlink()  # a rerun must not keep an earlier twin's files
    piles = (write_piles(pile_runs, out, o.mm_per_px, np.random.default_rng([o.seed, 1]), o.camera)
             if o.piles else ([], [], []))
    mats = write_mats(mat_runs, out, p.cfg, o, np.random.default_rng([o.seed, 2])) if o.bending else None
    doc = recordings_doc(o, p.cfg, piles, mats)
    if repeated:
        doc["notes"] += (f"; {len(repeated)} pile(s) did not form a cone the camera could measure (a flank rising "
                         "outward) and were repeated, as a lab repeats a failed test")
    (out / FILE_NAME).write_text(yaml.safe_dump(doc, sort_keys=False))
    rec = load_recordings(out)  # the twin is only done when its recordings load
    recorded = {**({"angle_deg": summary_of(piles[1])} if o.piles else {}),
                **({"strength_Pa": summary_of(mats[2])} if mats else {})}
    truth = {
        "mechanism": o.mechanism, "strength": o.strength, "entry": p.entry,
        "outside_library": o.mechanism in ts.OUTSIDE, "pairs_changed": p.pairs,
        "main_parameter": None if o.mechanism == ts.NONE or o.mechanism in ts.OUTSIDE else {
            "name": ts.MAIN[o.mechanism].parameter, "off": ts.MAIN[o.mechanism].off,
            "documented_range": list(ts.documented_range(o.mechanism)),
            "value": ts.main_value(o.mechanism, o.strength), "others": ts.MAIN[o.mechanism].why},
        "config": str(p.base_config), "profile": o.profile, "overlay": str(overlay_path),
        "levels_calibrated": p.levels, "levels_used": levels,
        "retuned": {ANGLE_FACTOR: {"from": p.levels.get(ANGLE_FACTOR), "to": levels.get(ANGLE_FACTOR)},
                    "bending_test.bonds.force_factor": {"from": float(p.cfg["bending_test"]["bonds"]["force_factor"]),
                                                         "to": ff}},
        "concealment": record, "seeds": p.seeds, "piles_repeated": repeated, "recorded": recorded,
        "recorded_vs_baseline": how_well(record, recorded),
        "camera": {"kind": o.camera, "mm_per_px": o.mm_per_px, "shots": piles[2]},
        "load_cell": {"noise_share_of_peak": o.load_noise, "lab_dt_s": o.lab_dt_s,
                      "displacement_offset_m": o.displacement_offset_m} if o.bending else None,
        "runs": {"piles": [str(f) for f in pile_runs], "mats": [str(f) for f in mat_runs]},
        "recordings": {"folder": str(out), "what": rec.what()},
        "options": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(o).items()},
        "wall_time_s": round(time.time() - t0, 1),
    }
    Path(o.truth).parent.mkdir(parents=True, exist_ok=True)
    write_json_atomic(Path(o.truth), truth)
    log(f"wrote {out / FILE_NAME} ({'; '.join(rec.what())}) and the truth {o.truth}")
    return truth


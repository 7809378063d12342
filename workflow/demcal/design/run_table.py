"""The run tables of the design stages: run ids, seeds, coded and actual levels (design.csv),
each run's row, and the collected results (runs.csv, runs_detail.csv).

Everything is a pure function of the config, so the same config gives the same runs and seeds.
"""
from __future__ import annotations

import pandas as pd

from demcal.config.fingerprint import text_hash
from demcal.design.factors import factor_table, pb_factor_names
from demcal.design.levels import actual_levels, check_levels
from demcal.errors import UserError
from demcal.files import load_result
from demcal.stats import designs
from demcal.stats.rsm import BLOCK

ACTUAL = "{}_actual"   # design.csv column of a factor's run level
DETAIL_KEYS = ("angle_deg", "angle_image_deg", "angle_left_deg", "angle_right_deg", "n_particles",
               "simulated_time_s", "wall_time_s")


def run_id(i: int) -> str:
    return f"{i:02d}"


def pb_design(cfg) -> pd.DataFrame:
    names = pb_factor_names(cfg)
    sc = cfg["screening"]
    d = designs.plackett_burman(len(names), int(sc["runs"]), names=names)[names]
    return _with_ids(d, sc["seed_base"], int(sc.get("replicates", 1)))


def bbd_design(cfg, names) -> pd.DataFrame:
    names = list(names)
    if not 3 <= len(names) <= 7:
        raise UserError(f"response_surface: a Box-Behnken design needs 3-7 factors, got {names}")
    rs = cfg["response_surface"]
    d = designs.box_behnken(len(names), center=int(rs["center_points"]), names=names)
    return _with_ids(d, rs["seed_base"], int(rs["replicates"]))


def _with_ids(d: pd.DataFrame, seed_base: int, replicates: int = 1) -> pd.DataFrame:
    """Run ids and seeds. One replicate is the paper's layout: run i has seed seed_base + i. With
    several, replicate r of every design point runs with seed seed_base + r (common random
    numbers: within a replicate, points differ by their setting, not their packing; a repeated
    centre point takes seed_base + r + R, + 2R, ...), and r is the run's block in the ANOVA."""
    d = d.reset_index(drop=True).astype(int)
    if replicates == 1:
        seeds = [int(seed_base) + i for i in range(1, len(d) + 1)]
    else:
        # a point repeated inside the design (the centre) needs its own seed in each replicate,
        # or its repeats would be the same run: occurrence k of it gets seed_base + r + R (k - 1)
        occurrence = d.groupby(list(d.columns)).cumcount().to_numpy()
        n_points = len(d)
        d = pd.concat([d] * replicates, ignore_index=True)
        blocks = [r for r in range(1, replicates + 1) for _ in range(n_points)]
        d.insert(0, BLOCK, blocks)
        seeds = [int(seed_base) + r + replicates * int(k) for r, k in zip(blocks, list(occurrence) * replicates)]
    d.insert(0, "seed", seeds)
    d.insert(0, "run", [run_id(i) for i in range(1, len(d) + 1)])
    return d


def stage_tables(cfg, stage: str, names) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(factor table, design with run levels) of a stage: what its setup rule writes.

    The setup rules also pass a digest of these tables as a parameter, so that a change of a
    range, a centre-point count or a seed base rewrites them (Snakemake reruns a job whose
    parameters changed); without it, a stale design.csv would disagree with the runs.
    """
    names = list(names)
    ft = factor_table(cfg, names, stage)
    cols = ["factor", "parameter", "pair", "low", "high", "unit"] if stage == "pb" else \
        ["factor", "parameter", "pair", "low", "center", "high", "unit"]
    design = pb_design(cfg) if stage == "pb" else bbd_design(cfg, names)
    act = actual_levels(cfg, design, names, stage)
    out = design.copy()
    for n in names:
        out[ACTUAL.format(n)] = act[n]
    return ft[cols], out


def stage_digest(cfg, stage: str, names) -> str:
    ft, design = stage_tables(cfg, stage, names)
    return text_hash(ft.to_csv(index=False) + design.to_csv(index=False))


def read_design(path) -> pd.DataFrame:
    try:
        return pd.read_csv(path, dtype={"run": str})
    except FileNotFoundError:
        raise UserError(f"design table {path} not found") from None


def row_of(design: pd.DataFrame, run: str) -> dict:
    """{'seed': int, 'levels': {factor: run level}} of one run of a design table."""
    sel = design[design["run"] == str(run)]
    if sel.empty:
        raise UserError(f"no run {run!r} in the design (runs {', '.join(design['run'])})")
    row = sel.iloc[0]
    names = [c[: -len("_actual")] for c in design.columns if c.endswith("_actual")]
    return {"seed": int(row["seed"]), "levels": {n: float(row[ACTUAL.format(n)]) for n in names}}


def collect_runs(design: pd.DataFrame, factors: pd.DataFrame, results: dict, measure: str,
                 response: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """`results` maps run id -> result.json path. Returns (run table in the layout of the paper's
    Table 2 / Table 5: run, coded factors, response; detail table: seed, run levels, both angle
    measurements, particles, wall time). Every result must carry its row's seed and levels."""
    names = list(factors["factor"])
    runs, detail = [], []
    for _, row in design.iterrows():
        rid = row["run"]
        if rid not in results:
            raise UserError(f"run {rid}: no result")
        res = load_result(results[rid])
        expected = row_of(design, rid)
        if int(res["seed"]) != expected["seed"]:
            raise UserError(f"run {rid}: result.json has seed {res['seed']}, the design says {expected['seed']}")
        check_levels(expected["levels"], res.get("factor_levels", {}), f"run {rid}")
        block = {BLOCK: str(row[BLOCK])} if BLOCK in design else {}
        runs.append({"run": int(rid), **block, **{n: int(row[n]) for n in names},
                     response: round(float(res[measure]), 4)})
        detail.append({"run": int(rid), "seed": expected["seed"],
                       **{ACTUAL.format(n): expected["levels"][n] for n in names},
                       **{k: res.get(k) for k in DETAIL_KEYS}})
    return pd.DataFrame(runs), pd.DataFrame(detail)

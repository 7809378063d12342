"""Run-table assembly and paper-style tables for the Snakemake study.

* `collect_runs`: design + every run's result.json -> the run table in the layout of
  tests/data/paper/table2_pb_runs.csv (run, coded factors, response) and a detail table
  (seed, actual levels, both angle measurements, particles, wall time).
* `paper_table`: a CSV written also as Markdown (Tables 2, 3, 5, 6, 7).
* `choose_optimum`: pick one of the target-hitting solutions as config.optimisation.choose says.
* `verification_summary`: results/verify/summary.json.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from demcal.errors import UserError


def load_result(path) -> dict:
    return json.loads(Path(path).read_text())


def collect_runs(design: pd.DataFrame, factors: pd.DataFrame, results: dict, measure: str,
                 response: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """`results` maps run id -> result.json path. Returns (run table, detail table)."""
    names = list(factors["factor"])
    runs, detail = [], []
    for _, row in design.iterrows():
        rid = row["run"]
        if rid not in results:
            raise UserError(f"run {rid}: no result")
        res = load_result(results[rid])
        if int(res["seed"]) != int(row["seed"]):
            raise UserError(f"run {rid}: result.json has seed {res['seed']}, the design says {row['seed']}")
        angle = float(res[measure])
        runs.append({"run": int(rid), **{n: int(row[n]) for n in names}, response: round(angle, 4)})
        d = {"run": int(rid), "seed": int(row["seed"])}
        for _, f in factors.iterrows():
            c, h = (f["low"] + f["high"]) / 2, (f["high"] - f["low"]) / 2
            d[f"{f['factor']}_actual"] = c + int(row[f["factor"]]) * h
            lv = res.get("factor_levels", {}).get(f["factor"])
            if lv is not None and not math.isclose(lv, d[f"{f['factor']}_actual"], rel_tol=1e-6, abs_tol=1e-12):
                raise UserError(f"run {rid}: simulated {f['factor']}={lv}, the design says {d[f['factor'] + '_actual']}")
        for k in ("angle_deg", "angle_image_deg", "angle_left_deg", "angle_right_deg", "n_particles",
                  "simulated_time_s", "wall_time_s"):
            d[k] = res.get(k)
        detail.append(d)
    return pd.DataFrame(runs), pd.DataFrame(detail)


def _fmt(v):
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            return ""
        return f"{v:.4g}" if abs(v) < 1e-3 and v != 0 else f"{v:.4f}".rstrip("0").rstrip(".")
    return str(v)


def to_markdown(df: pd.DataFrame, title: str = "") -> str:
    cols = list(df.columns)
    lines = ([f"**{title}**", ""] if title else []) + ["| " + " | ".join(cols) + " |",
                                                       "|" + "---|" * len(cols)]
    for _, r in df.iterrows():
        lines.append("| " + " | ".join(_fmt(r[c]) for c in cols) + " |")
    return "\n".join(lines) + "\n"


def paper_table(df: pd.DataFrame, csv_path, title: str) -> None:
    csv_path = Path(csv_path)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(csv_path, index=False)
    csv_path.with_suffix(".md").write_text(to_markdown(df, title))


def choose_optimum(solutions: pd.DataFrame, names: list[str], how: str) -> pd.Series:
    if solutions.empty:
        raise UserError("optimisation: no setting in the design box hits the target (see optimum_note.txt); "
                        "widen response_surface.ranges or check optimisation.target_deg")
    dist = np.sqrt((solutions[[f"coded_{n}" for n in names]] ** 2).sum(axis=1))
    sol = solutions.assign(distance_to_center=dist)
    if how == "nearest_center":
        i = sol["distance_to_center"].idxmin()
    elif how == "highest_desirability":
        i = sol.sort_values(["desirability", "distance_to_center"], ascending=[False, True]).index[0]
    else:
        raise UserError(f"optimisation.choose: unknown rule {how!r}")
    return sol.loc[i]


def verification_summary(calibrated: dict, predicted: float, target: float, angles: list[float],
                         seeds: list[int], measure: str) -> dict:
    a = np.asarray(angles, dtype=float)
    mean = float(a.mean())
    sd = float(a.std(ddof=1)) if len(a) > 1 else float("nan")
    return {
        "calibrated": {k: float(v) for k, v in calibrated.items()},
        "target_deg": float(target),
        "predicted_deg": float(predicted),
        "simulated_mean_deg": mean,
        "simulated_sd_deg": sd if math.isfinite(sd) else None,
        "relative_error_percent": 100.0 * abs(mean - target) / target,
        "n_repeats": int(len(a)),
        "seeds": [int(s) for s in seeds],
        "angles_deg": [float(x) for x in a],
        "measure": measure,
    }

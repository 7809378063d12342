"""The files of a sequential calibration in the workflow (workflow/rules/sequential.smk): where a
round's runs live, the history they make, the rounds table and its figure.

Decision k (results/sequential/decisions/k.json) is `sequential.decide` on the runs of the rounds
before it; its runs are results/sequential/runs/k/SEED/ (one fresh seed per run, so the seed names
the run). A run's setting is read back from its result.json (`factor_levels`: the levels the run
received, rounded as every run's are), not from the proposal.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from demcal.calibrate.sequential import Fidelities, Settings, default_start_settings
from demcal.errors import UserError
from demcal.files import load_result

ROOT = "results/sequential"


def fidelities_of(cfg_calibration: dict, n_factors: int) -> Fidelities | None:
    """calibration.fidelities as the rule's Fidelities (None: one fidelity, the study profile).
    cheap_settings null: 4 x the expensive start's settings."""
    f = cfg_calibration.get("fidelities") or {}
    if not f.get("cheap"):
        return None
    n_hi = cfg_calibration["sequential"].get("start_settings") or default_start_settings(n_factors)
    return Fidelities(cheap_settings=int(f.get("cheap_settings") or 4 * n_hi), cheap_seeds=int(f.get("cheap_seeds", 2)))


def settings_of(cfg_sequential: dict) -> Settings:
    """calibration.sequential (schema defaults filled) as the rule's Settings."""
    s = cfg_sequential
    return Settings(batch=int(s["batch"]), seed=int(s["seed"]), max_runs=int(s["max_runs"]),
                    threshold=float(s["threshold"]), acquisition=str(s["acquisition"]),
                    start_settings=s.get("start_settings"), start_seeds=int(s["start_seeds"]),
                    seed_base=int(s["seed_base"]), min_spacing=float(s["min_spacing"]))


FOLDER = {"expensive": "runs", "cheap": "cheap"}   # the study's profile, calibration.fidelities.cheap


def run_folder(round_index: int, seed: int, fidelity: str = "expensive") -> str:
    return f"{ROOT}/{FOLDER[fidelity]}/{round_index}/{seed}"


def round_run_files(decision: dict, fidelity: str = "expensive") -> list[str]:
    """result.json of every run of this fidelity the decision asked for (none when it handed over).
    A single-fidelity decision has no `fidelity` list: all its runs are the study profile's."""
    if decision["action"] != "simulate":
        return []
    fids = decision.get("fidelity") or ["expensive"] * len(decision["seeds"])
    return [f"{run_folder(decision['round'], s, f)}/result.json" for s, f in zip(decision["seeds"], fids) if f == fidelity]


def bounds_of(factors: pd.DataFrame) -> tuple[list[str], np.ndarray]:
    return list(factors["factor"]), factors[["low", "high"]].to_numpy(dtype=float)


def history_of(decisions: list[dict], names: list[str], measure: str, read=load_result,
               fidelity: str = "expensive") -> list[dict]:
    """The finished runs (of one fidelity) of the decisions, in order: {setting, seed, value, round}."""
    out = []
    for d in decisions:
        for path in round_run_files(d, fidelity):
            r = read(path)
            levels = r.get("factor_levels") or {}
            missing = [n for n in names if n not in levels]
            if missing:
                raise UserError(f"{path}: factor_levels lacks {missing}: not a run of this search's factors; "
                                f"remove {Path(path).parent} and rerun")
            value = r.get(measure)
            if value is None or not np.isfinite(float(value)):
                raise UserError(f"{path}: {measure} is {value!r}: this run gave no angle; see its log")
            out.append({"setting": [float(levels[n]) for n in names], "seed": int(r.get("seed", -1)),
                        "value": float(value), "round": int(d["round"])})
    return out


def load_search(factors_csv, final_json, decision_jsons, measure: str):
    """What the end-of-search rules read: (factor names, bounds, final decision, every decision up
    to and including it, the expensive runs, the cheap runs)."""
    names, bounds = bounds_of(pd.read_csv(factors_csv, keep_default_na=False))
    final = json.loads(Path(final_json).read_text())
    decisions = [json.loads(Path(f).read_text()) for f in decision_jsons] + [final]
    return (names, bounds, final, decisions, history_of(decisions, names, measure),
            history_of(decisions, names, measure, fidelity="cheap"))


def rounds_table(history: list[dict], names: list[str], measure: str, cheap: list[dict] | None = None) -> pd.DataFrame:
    """One row per run: round, fidelity (expensive = the study profile), seed, levels, response."""
    rows = [{"round": h["round"], "fidelity": fid, "seed": h["seed"], **dict(zip(names, h["setting"])), measure: h["value"]}
            for fid, runs in (("expensive", history), ("cheap", cheap or [])) for h in runs]
    return pd.DataFrame(rows, columns=["round", "fidelity", "seed", *names, measure]).sort_values(
        ["round", "seed"], kind="stable").reset_index(drop=True)


def search_summary(final: dict, decisions: list[dict], history: list[dict], names: list[str], bounds,
                   threshold: float) -> dict:
    """What results/sequential/summary.json says: how the search ended and where it handed over."""
    a = final.get("assessment") or {}
    return {"method": "sequential", "factors": names, "bounds": np.asarray(bounds).tolist(),
            "rounds": len(decisions) - 1, "runs": len(history), "reason": final.get("reason"), "threshold": threshold,
            "hit_probability": a.get("hit_probability"), "best_setting": dict(zip(names, final["best_setting"])),
            "predicted_mean": a.get("predicted_mean"), "predicted_sd_of_mean": a.get("predicted_sd"),
            "seed_noise_sd": a.get("noise_sd"), "seed_noise_df": a.get("noise_df"),
            "hit_probability_by_round": [(d.get("assessment") or {}).get("hit_probability") for d in decisions]}


def search_figure(table: pd.DataFrame, summary: dict, measure: str, target: float, tolerance: float, out_png) -> None:
    """Every run of the search against its run number, the target band, and the hit probability
    of the emulator's best setting after each round."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.8))
    ax.axhspan(target - tolerance, target + tolerance, color="tab:green", alpha=0.15, label="target +- tolerance")
    ax.axhline(target, color="tab:green", lw=1)
    low = table["fidelity"] == "cheap"
    if low.any():
        ax.plot(table.index[low] + 1, table.loc[low, measure], ".", color="grey", label="cheap fidelity")
    for k, g in table[~low].groupby("round"):
        ax.plot(g.index + 1, g[measure], "o", label=f"round {k}" if k < 8 else None)
    ax.set_xlabel("run")
    ax.set_ylabel(measure)
    ax.legend(fontsize=7)
    p = [v for v in summary["hit_probability_by_round"] if v is not None]
    bx.plot(range(1, len(p) + 1), p, "o-")
    bx.axhline(summary["threshold"], color="grey", ls="--", lw=1, label="threshold")
    bx.xaxis.get_major_locator().set_params(integer=True)
    bx.set_ylim(0, 1)
    bx.set_xlabel("rounds finished")
    bx.set_ylabel("hit probability of the best setting")
    bx.set_title(f"handed over: {summary['reason']}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def write_decision(decision: dict, path) -> None:
    Path(path).write_text(json.dumps(decision, indent=2) + "\n")

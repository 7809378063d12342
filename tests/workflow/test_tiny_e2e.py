"""End to end: config/tiny.yaml, with its factors under free names (tests/workflow/named_factors.py:
X9 -> gamma_RRS, ...), through the whole DAG on real YADE, then the report, then a rerun that must
do nothing. The names are the only difference: seeds, levels and physics are config/tiny.yaml's.

Slow (real simulations: 24 repose runs of 40-150 s, the refine stage's runs (at most 6) of ~40 s and 2 bending runs
of ~35 s, on 2 cores). DEMCAL_E2E_WORKDIR=DIR runs it in DIR
(resuming whatever is missing there) instead of a fresh temporary folder.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from demcal.paths import ROOT
from demcal.stats import designs, tables

from .named_factors import NAMES, write_named_config

SNAKEMAKE = Path(sys.executable).parent / "snakemake"

pytestmark = [pytest.mark.yade, pytest.mark.slow]


def smk(workdir, *args, timeout=3600):
    return subprocess.run([str(SNAKEMAKE), "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
                           "--configfile", str(workdir / "study_named.yaml"), *args],
                          capture_output=True, text=True, timeout=timeout)


# The refine stage at CI size: tiny.yaml's own (+-5 deg, up to 50 runs) ended calibrated after 41
# runs (2026-12-16, docs/calibration.md "Measured at tiny"), ~25 min of the suite on shared cores.
# Here it is held to 6 runs (12 until 2026-12-24; the suite's time): every step runs (line,
# checkpoint decisions, rounds at their points' levels with the common refine seeds, the verdict and
# calibration.json); which verdict a budget of 6 runs reaches at a seed sd of ~6 deg is chance, so
# both are checked for what they must say.
CI_REFINE = {"refine": True, "tolerance_deg": 5.0, "max_runs": 6, "first_seeds": 2, "max_seeds": 8,
             "seed_base": 5000}


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    wd = Path(os.environ.get("DEMCAL_E2E_WORKDIR") or tmp_path_factory.mktemp("tiny"))
    write_named_config(wd / "study_named.yaml", refine=CI_REFINE)
    res = smk(wd, "-j2", "--keep-going", "--rerun-incomplete")
    assert res.returncode == 0, res.stdout[-5000:] + res.stderr[-5000:]
    rep = smk(wd, "--report", str(wd / "results" / "report.html"), timeout=600)
    assert rep.returncode == 0, rep.stdout[-3000:] + rep.stderr[-3000:]
    return wd


EXPECTED = [
    "pb/factors.csv", "pb/design.csv", "pb/runs.csv", "pb/runs_detail.csv", "pb/pb_significance.csv",
    "pb/pb_summary.json", "pb/pb_pareto.png", "pb/pb_half_normal.png", "pb/table2_pb_runs.csv",
    "pb/table2_pb_runs.md", "pb/table3_pb_significance.csv", "pb/table3_pb_significance.md", "pb/piles.png",
    "bbd/factors.csv", "bbd/design.csv", "bbd/runs.csv", "bbd/bbd_anova_full.csv", "bbd/bbd_anova_reduced.csv",
    "bbd/bbd_models.json", "bbd/bbd_diagnostics.csv", "bbd/table5_bbd_runs.csv", "bbd/table5_bbd_runs.md",
    "bbd/table6_anova_full.csv", "bbd/table6_anova_full.md", "bbd/table7_anova_reduced.csv",
    "bbd/table7_anova_reduced.md", "bbd/bbd_reduced_predicted_vs_actual.png", "bbd/piles.png",
    "optimum/optimum.json", "optimum/optimum_solutions.csv", "optimum/solutions.csv", "optimum/solutions.md",
    "verify/summary.json", "verify/verification.png", "verify/runs.csv",
    "verify/piles.png", "bending/summary.json", "bending/runs.csv", "bending/curves.png", "bending/mats.png",
    "summary.html", "summary.md", "comparison_with_paper.csv", "report.html",
    "refine/line.json", "calibrated/calibration.json", "calibrated/rounds.csv", "calibrated/rounds.png",
]


def test_every_output_exists(workdir):
    missing = [p for p in EXPECTED if not (workdir / "results" / p).is_file()]
    assert not missing
    assert any((workdir / "results" / "bbd" / "surfaces").glob("*.png"))
    for stage, n in (("pb", 8), ("bbd", 14)):
        assert len(list((workdir / "results" / stage / "runs").glob("*/pile.png"))) == n


def test_run_tables_parse_and_match_results(workdir):
    r = workdir / "results"
    for stage, kind, n in (("pb", "pb", 8), ("bbd", "bbd", 14)):
        f = tables.read_factors(r / stage / "factors.csv", kind=kind)
        runs = tables.read_runs(r / stage / "runs.csv", f)
        assert len(runs) == n
        designs.validate_design(runs, kind, list(f["factor"]))
        for _, row in runs.iterrows():
            res = json.loads((r / stage / "runs" / f"{int(row['run']):02d}" / "result.json").read_text())
            assert math.isclose(row["repose_angle_deg"], res["angle_deg"], abs_tol=1e-4)
        paper_style = pd.read_csv(r / stage / ("table2_pb_runs.csv" if stage == "pb" else "table5_bbd_runs.csv"))
        assert paper_style.equals(pd.read_csv(r / stage / "runs.csv"))
    for t in ("pb/table3_pb_significance.csv", "bbd/table6_anova_full.csv", "bbd/table7_anova_reduced.csv"):
        df = pd.read_csv(r / t)
        assert len(df) > 0 and "p" in df


def test_free_factor_names_carry_through(workdir):
    """Design, run tables, model terms, optimum and each run's levels use the free names."""
    r = workdir / "results"
    pb = ["e_RHB_RRS", "mur_RHB_RRS", "e_RRS", "mus_RRS_steel"]
    bbd = ["mur_RRS", "gamma_RRS", "gamma_RHB_RRS"]
    assert list(pd.read_csv(r / "pb" / "factors.csv")["factor"]) == pb
    assert list(pd.read_csv(r / "bbd" / "factors.csv")["factor"]) == bbd
    assert {f"{n}_actual" for n in bbd} <= set(pd.read_csv(r / "bbd" / "design.csv").columns)
    full = json.loads((r / "bbd" / "bbd_models.json").read_text())["full"]
    assert full["terms"] == bbd + ["mur_RRS:gamma_RRS", "mur_RRS:gamma_RHB_RRS", "gamma_RRS:gamma_RHB_RRS",
                                   "mur_RRS^2", "gamma_RRS^2", "gamma_RHB_RRS^2"]
    assert "mur_RRS*gamma_RRS" in full["equation_coded"]
    assert sorted(json.loads((r / "optimum" / "optimum.json").read_text())["calibrated"]) == sorted(bbd)
    res = json.loads((r / "bbd" / "runs" / "01" / "result.json").read_text())
    assert sorted(res["factor_levels"]) == sorted(bbd)
    assert not set(res["factor_levels"]) & set(NAMES)  # no X-numbered id left anywhere


def test_verify_summary_agrees_with_runs(workdir):
    r = workdir / "results"
    s = json.loads((r / "verify" / "summary.json").read_text())
    opt = json.loads((r / "optimum" / "optimum.json").read_text())
    runs = pd.read_csv(r / "verify" / "runs.csv")
    assert s["n_repeats"] == len(runs) == 2
    assert math.isclose(s["simulated_mean_deg"], runs["repose_angle_deg"].mean(), rel_tol=1e-9)
    assert math.isclose(s["simulated_sd_deg"], runs["repose_angle_deg"].std(ddof=1), rel_tol=1e-9)
    assert math.isclose(s["relative_error_percent"],
                        100 * abs(s["simulated_mean_deg"] - s["target_deg"]) / s["target_deg"], rel_tol=1e-9)
    assert s["target_deg"] == 37.36
    assert s["calibrated"] == opt["calibrated"]
    f = pd.read_csv(r / "bbd" / "factors.csv").set_index("factor")
    for k, v in s["calibrated"].items():
        assert f.loc[k, "low"] - 1e-9 <= v <= f.loc[k, "high"] + 1e-9
    for seed in s["seeds"]:
        res = json.loads((r / "verify" / "runs" / str(seed) / "result.json").read_text())
        assert res["seed"] == seed
        for k, v in s["calibrated"].items():
            assert math.isclose(res["factor_levels"][k], v, rel_tol=1e-8)


def test_bending_summary_agrees_with_runs(workdir):
    r = workdir / "results"
    s = json.loads((r / "bending" / "summary.json").read_text())
    # the mats are made at the final setting: the refine stage's, which calibration.json reports
    final = json.loads((r / "calibrated" / "levels.json").read_text())["calibrated"]
    cal = json.loads((r / "calibrated" / "calibration.json").read_text())
    assert final == {k: v["value"] for k, v in cal["parameters"].items()} == s["calibrated"]
    assert s["setting"] == "the calibrated setting (refine stage)"
    assert s["seeds"] == [1, 2] and s["n_repeats"] == 2 and s["profile"] == "tiny"
    peaks = []
    for seed, row in zip(s["seeds"], s["runs"]):
        res = json.loads((r / "bending" / "runs" / str(seed) / "result.json").read_text())
        assert res["seed"] == seed == row["seed"]
        assert row["bending_strength_Pa"] == res["bending_strength_Pa"]
        for k, v in final.items():
            assert math.isclose(res["factor_levels"][k], v, rel_tol=1e-8)
        peaks.append(res["bending_strength_Pa"])
    assert s["strengths_Pa"] == peaks
    assert math.isclose(s["mean_strength_Pa"], sum(peaks) / 2, rel_tol=1e-12)
    assert math.isclose(s["sd_strength_Pa"], pd.Series(peaks).std(ddof=1), rel_tol=1e-9)
    assert s["measured_strength_Pa"] == 51009.0 and s["paper_simulated_strength_Pa"] == 50300.0
    assert math.isclose(s["relative_error_percent"], 100 * abs(s["mean_strength_Pa"] - 51009.0) / 51009.0,
                        rel_tol=1e-9)
    assert s["r2_mean_curve"] is None and "measured_curve_csv" in s["r2_reason"]  # tiny has no measured curve
    assert (r / "bending" / "curves.png").stat().st_size > 10_000
    md = (r / "summary.md").read_text()
    assert "Bending verification (2 seeds at the calibrated setting (refine stage))" in md
    assert "How far profile 'tiny' is from convergence" in md and "100x softer" in md


def test_refine_stage_ends_with_a_verdict_that_agrees_with_its_runs(workdir):
    """The refine stage at CI size: rounds as checkpoint decisions, each round's runs at its point's
    levels with the refine seeds, and calibration.json's verdict agreeing with its last round: a
    95 % interval inside 37.36 +- 5 deg when `calibrated`, otherwise the reason it stopped."""
    r = workdir / "results"
    cal = json.loads((r / "calibrated" / "calibration.json").read_text())
    assert cal["tolerance_deg"] == 5.0 and cal["target_deg"] == 37.36
    rounds = pd.read_csv(r / "calibrated" / "rounds.csv")
    decisions = sorted((r / "refine" / "decisions").glob("*.json"), key=lambda p: int(p.stem))
    assert len(rounds) == cal["rounds"] == len(decisions) - 1 >= 1
    used = set()
    for k, row in rounds.iterrows():
        d = json.loads(decisions[k].read_text())
        assert d["action"] == "simulate" and d["n_seeds"] == row["seeds"]
        angles = []
        for seed in range(5001, 5001 + d["n_seeds"]):
            res = json.loads((r / "refine" / "points" / d["point"] / "runs" / str(seed) / "result.json").read_text())
            assert res["seed"] == seed
            for name in ("mur_RRS", "gamma_RRS", "gamma_RHB_RRS"):
                assert math.isclose(res["factor_levels"][name], row[name], rel_tol=1e-9)
            angles.append(res["angle_deg"])
            used.add((d["point"], seed))
        assert math.isclose(row["mean_deg"], sum(angles) / len(angles), rel_tol=1e-12)
    last = rounds.iloc[-1]
    final = json.loads(decisions[-1].read_text())
    if cal["status"] == "calibrated":
        assert final["action"] == "calibrated"
        low, high = cal["verified"]["ci95_deg"]
        assert 37.36 - 5.0 <= low <= cal["verified"]["mean_deg"] <= high <= 37.36 + 5.0
        assert last["inside"] and math.isclose(last["mean_deg"], cal["verified"]["mean_deg"], rel_tol=1e-12)
        assert cal["verified"]["n_seeds"] == last["seeds"]
    else:
        assert cal["status"] == "not_calibrated" and final["action"] == "not_calibrated" and cal["reason"]
        assert math.isclose(last["mean_deg"], cal["last_round"]["mean_deg"], rel_tol=1e-12)
    assert cal["refine_runs"] == len(used) <= CI_REFINE["max_runs"]
    assert cal["dem_runs"] == 8 + 14 + 2 + len(used)
    assert "Calibration status:" in (r / "summary.md").read_text()


def test_report_renders(workdir):
    html = (workdir / "results" / "report.html").read_text(errors="replace")
    assert len(html) > 100_000 and "Study summary" in html
    assert "curves.png" in html and "mats.png" in html  # the bending figures are in the report
    assert "rounds.png" in html  # and the refine rounds


def test_rerun_does_nothing(workdir):
    res = smk(workdir, "-n", timeout=600)
    assert res.returncode == 0
    assert "Nothing to be done" in res.stdout + res.stderr, res.stdout[-3000:]

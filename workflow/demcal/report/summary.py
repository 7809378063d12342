"""The study summary at the top of the report: calibrated parameters, fit quality, verification
error, and our numbers next to the paper's published ones (config/paper)."""
from __future__ import annotations

import html
import json
from pathlib import Path

import pandas as pd
import yaml

from demcal.report.tables import to_markdown

WHY_DIFFERENT = (
    "Our numbers differ from the paper's because the simulations differ, not the statistics "
    "(`snakemake reanalysis` reproduces the paper's Tables 3, 6 and 7 from its own run tables): the "
    "paper used EDEM with true JKR cohesion at unprinted particle sizes and cylinder dimensions, we "
    "run YADE with a DMT-type constant adhesion corrected per pair, coarse-grained spheres and the "
    "fidelity profile '{profile}' (scaled particles, softened stiffness, faster lift); the angle is "
    "measured by '{measure}' and each run has its own seed, so the responses, the fitted surfaces and "
    "hence the calibrated parameters are our own.")


PAPER_BENDING = (
    "The paper's simulated {paper:,.0f} Pa comes from its EDEM model at the optimum (it prints neither "
    "its mould, its bending rig nor how the pressed mat holds together); ours bonds the held contacts "
    "of a smaller specimen mould (JCFpm bonds, docs/bending.md).")
WHY_BENDING_FITTED = (
    "Bending: at 'tiny' this is not an independent verification: the bond rule's force_factor "
    "(bending_test.bonds) was fitted so that the tiny profile, seed 1, at the baseline parameters gives "
    "about the measured {measured:,.0f} Pa, so agreement there is by construction; what this check "
    "shows is how far the calibrated optimum (other surface energies and rolling friction, hence another packing and other bond strengths) and "
    "the seed scatter (the SD; a tiny mat is 2-3 particles thick) move the strength away from it.")
WHY_BENDING_UNFITTED = (
    "Bending: the bond rule's force_factor was fitted at the 'tiny' profile only (seed 1 at the "
    "baseline gives about the measured {measured:,.0f} Pa); at '{profile}' it is not recalibrated, so "
    "the error here measures how the fitted bond rule carries over to this profile, together with "
    "the optimum and the seed scatter.")


def why_bending(b: dict, profile: str) -> str:
    """Why our bending strength differs from the measurement and from the paper's simulation."""
    text = (WHY_BENDING_FITTED if profile == "tiny" else WHY_BENDING_UNFITTED).format(
        measured=b.get("measured_strength_Pa") or float("nan"), profile=profile)
    if b.get("paper_simulated_strength_Pa") is not None:
        text += " " + PAPER_BENDING.format(paper=b["paper_simulated_strength_Pa"])
    return text


def _bending_rows(add, b, pver):
    def r(x, nd=0):  # a blank cell, not "None", where there is no number (one seed, no curve)
        return "" if x is None else round(x, nd)
    add("bending measured strength (Pa)", r(b["measured_strength_Pa"]), pver.get("measured_bending_strength_Pa", ""))
    add("bending strength mean (Pa)", r(b["mean_strength_Pa"]), pver.get("simulated_bending_strength_Pa", ""),
        f"{b['n_repeats']} seeds at {b.get('setting', 'the optimum')}, profile {b['profile']}")
    add("bending strength SD (Pa)", r(b["sd_strength_Pa"]), "")
    add("bending relative error (%)", r(b["relative_error_percent"], 2), pver.get("bending_relative_error_percent", ""))
    add("bending curve R2 (mean curve)", r(b["r2_mean_curve"], 4), pver.get("bending_curve_fit_R2", ""),
        b["r2_reason"] or "")


def _load(p):
    return json.loads(Path(p).read_text())


def _anova_rows(add, ours_csv, paper_csv, label):
    if not ours_csv or not Path(ours_csv).exists() or not Path(paper_csv).exists():
        return
    ours = pd.read_csv(ours_csv).set_index("source")
    theirs = pd.read_csv(paper_csv, dtype=str).set_index("source")
    for src in ours.index:
        if src in theirs.index:
            add(f"{label} p {src}", f"{float(ours.loc[src, 'p']):.3g}", theirs.loc[src, "p"],
                f"SS {float(ours.loc[src, 'sum_sq']):.4g} vs {theirs.loc[src, 'sum_sq']}")


# A flank steeper than this is the wall of a sample that kept the cylinder's shape, not a slope
# the material slid to: the lab would photograph no repose angle, and the response saturates.
COLUMN_ANGLE_DEG = 80.0


def standing_columns(runs_csv) -> dict | None:
    """{n, of, runs, label}: the runs of one design stage whose angle is >= COLUMN_ANGLE_DEG."""
    if not runs_csv:
        return None
    runs = pd.read_csv(runs_csv)
    hit = runs[runs["angle_deg"] >= COLUMN_ANGLE_DEG]
    return {"n": int(len(hit)), "of": int(len(runs)), "runs": [int(r) for r in hit["run"]], "label": "run"}


def verification_columns(ver: dict) -> dict:
    """The same count for the verification repeats (named by seed)."""
    hit = [int(s) for s, a in zip(ver["seeds"], ver["angles_deg"]) if a >= COLUMN_ANGLE_DEG]
    return {"n": len(hit), "of": len(ver["angles_deg"]), "runs": hit, "label": "seed"}


def columns_sentence(cols: dict | None) -> str:
    """A warning when some runs stood as columns, else an empty string."""
    if not cols or not any(c and c["n"] for c in cols.values()):
        return ""
    parts = []
    for stage, c in cols.items():
        if c and c["n"]:
            label = c.get("label", "run") + ("" if c["n"] == 1 else "s")
            parts.append(f"{c['n']} of {c['of']} {stage} runs ({label} {', '.join(map(str, c['runs']))})")
    return ("Standing columns: " + "; ".join(parts) + f" gave angles >= {COLUMN_ANGLE_DEG:g} deg, i.e. "
            "the sample kept the cylinder's shape instead of forming a pile. The response saturates "
            "there, so a quadratic surface fits the design poorly (see lack of fit); if the target lies "
            "far from those runs, narrow response_surface.ranges towards it.")


def calibration_sentence(c: dict | None) -> str:
    """The refine stage's final answer in one line (empty when the stage is off)."""
    if not c:
        return ""
    r = c.get("verified") or c.get("last_round") or {}
    got = (f"{r['mean_deg']:.2f} deg, 95 % interval [{r['ci95_deg'][0]:.2f}, {r['ci95_deg'][1]:.2f}] "
           + (f"from {r['from']}" if r.get("from") else f"over {r['n_seeds']} seeds") if r else "no round")
    return (f"Calibration status: {c['status'].upper()} at target {c['target_deg']:g} +- {c['tolerance_deg']:g} deg "
            f"({'verified' if c['status'] == 'calibrated' else 'last round'}: {got}; {c['rounds']} rounds, "
            f"{c['dem_runs']} DEM runs, {c['run_seconds']:.0f} s of runs; paper: {c['paper']['verified_deg']} deg, "
            f"{c['paper']['relative_error_percent']} %). {c['reason']}.")


def convergence_sentence(profile: str, knobs: dict | None) -> str:
    """How far the study's fidelity profile is from the lab's conditions, with what the ladders measured
    (docs/profiles-and-convergence.md), so nobody mistakes the profile's parameters for the material's."""
    knobs = knobs or {}
    k, f, g = (float(knobs.get(n, 1.0)) for n in ("stiffness_reduction", "lift_speed_factor", "geometry_scale"))
    parts = []
    if k != 1:
        parts.append(f"particles {k:g}x softer than the material (measured at tiny, Table 1 centre: k = 100 "
                     "piles 17.6 deg [12.8, 22.5] steeper than at the real stiffness)")
    if f != 1:
        parts.append(f"the cylinder lifted {f:g}x faster than the lab's 100 mm/min (at tiny the angle moved "
                     "+16 deg from factor 100 to 3; at near-real adhesion the climb ends only between factors 3 and 1)")
    if g != 1:
        parts.append(f"cylinder and fill scaled x{g:g}")
    head = f"How far profile '{profile}' is from convergence (docs/profiles-and-convergence.md): "
    if not parts:
        return head + ("real stiffness and the lab's lift speed; its time step and particle size are not yet "
                       "shown converged.")
    return head + "; ".join(parts) + (". No profile is shown converged: these are the parameters of the model "
                                      "at this profile, not the real material's.")


def _calibration_rows(add, cal, paper, popt):
    """Rows of the refine stage's final answer: status, verified mean and interval, setting, cost."""
    pver = paper.get("verification", {})
    r = cal.get("verified") or cal.get("last_round")
    add("calibration status", cal["status"], "verified (one EDEM run, 0.71 %)",
        f"target +- {cal['tolerance_deg']:g} deg; {cal['reason']}")
    if r:
        add("calibrated mean (deg) [95 % interval]",
            f"{r['mean_deg']:.2f} [{r['ci95_deg'][0]:.2f}, {r['ci95_deg'][1]:.2f}]",
            pver.get("simulated_repose_mean_deg", ""), r.get("from") or f"{r['n_seeds']} seeds at the final setting")
        add("calibrated relative error (%)", round(r["relative_error_percent"], 2),
            pver.get("repose_relative_error_percent", ""))
    for k, v in cal["parameters"].items():
        add(f"final {k} ({v['unit']})", round(v["value"], 4), popt.get(k, ""), "after the refine stage")
    add("DEM runs, whole calibration", cal["dem_runs"], "", f"{cal['refine_runs']} of them in {cal['rounds']} refine rounds")
    add("CPU of the runs (core-hours)", round(cal["run_seconds"] / 3600, 2), "", "wall s of single-threaded runs")


def build(pb_sig, models, optimum, verify, paper_dir, profile, measure, screened_config,
          anova_full=None, anova_reduced=None, bending=None, pb_runs=None, bbd_runs=None,
          calibration=None, profile_knobs=None) -> dict:
    pb = pd.read_csv(pb_sig)
    mod = _load(models)
    opt = _load(optimum)
    ver = _load(verify)
    paper, p_pb = {}, None
    if paper_dir:  # config paper.dir: published numbers in the config/paper layout
        paper_dir = Path(paper_dir)
        if (paper_dir / "study.yaml").exists():
            paper = yaml.safe_load((paper_dir / "study.yaml").read_text())
        if (paper_dir / "table3_pb_significance.csv").exists():
            p_pb = pd.read_csv(paper_dir / "table3_pb_significance.csv")
    rows = []

    def add(quantity, ours, theirs, note=""):
        rows.append({"quantity": quantity, "this study": ours, "paper": theirs, "note": note})

    if p_pb is not None:
        common = [f for f in pb["factor"] if f in set(p_pb["factor"])]
        for f in common:
            ours = pb.set_index("factor").loc[f]
            theirs = p_pb.set_index("factor").loc[f]
            add(f"PB p-value {f}", f"{float(ours['p']):.3g}", theirs["p"], f"effect {ours['effect']:.3g} vs {theirs['effect']}")
    if paper_dir:
        _anova_rows(add, anova_full, Path(paper_dir) / "table6_anova_full.csv", "Table 6")
        _anova_rows(add, anova_reduced, Path(paper_dir) / "table7_anova_reduced.csv", "Table 7")
    pbm = paper.get("box_behnken", {})
    for key in ("R2", "R2_adj", "CV_percent", "adequate_precision", "lack_of_fit_p"):
        add(f"full model {key}", round(mod["full"].get(key) or float("nan"), 4), pbm.get("full_model", {}).get(key, ""))
    for key in ("R2", "R2_adj", "adequate_precision", "lack_of_fit_p"):
        add(f"reduced model {key}", round(mod["reduced"].get(key) or float("nan"), 4), pbm.get("reduced_model", {}).get(key, ""))
    popt = paper.get("optimum", {})
    for k, v in opt["calibrated"].items():
        add(f"calibrated {k}", round(v, 4), popt.get(k, ""), "")
    pver = paper.get("verification", {})
    add("target angle (deg)", ver["target_deg"], paper.get("repose_test", {}).get("measured_angle_deg", ""))
    add("verification mean (deg)", round(ver["simulated_mean_deg"], 3), pver.get("simulated_repose_mean_deg", ""),
        f"{ver['n_repeats']} seeds")
    add("verification SD (deg)", None if ver["simulated_sd_deg"] is None else round(ver["simulated_sd_deg"], 3), "")
    add("verification relative error (%)", round(ver["relative_error_percent"], 2),
        pver.get("repose_relative_error_percent", ""))
    cal = _load(calibration) if calibration else None
    if cal:
        _calibration_rows(add, cal, paper, popt)
    bend = _load(bending) if bending else None
    if bend:
        _bending_rows(add, bend, pver)
    comp = pd.DataFrame(rows)
    why = WHY_DIFFERENT.format(profile=profile, measure=measure) if paper else \
        "No published numbers given (config paper.dir): the 'paper' column is empty."
    if bend:
        why += " " + why_bending(bend, profile)
    head = {
        # the final answer: the refine stage's setting when it ran, else the model's optimum
        "calibrated": {k: v["value"] for k, v in cal["parameters"].items()} if cal else opt["calibrated"],
        "optimum": opt["calibrated"],
        "convergence": convergence_sentence(profile, profile_knobs),
        "predicted_deg": opt["predicted_deg"],
        "n_solutions": opt["n_solutions"],
        "rule": opt["rule"],
        "R2_reduced": mod["reduced"]["R2"],
        "R2_adj_reduced": mod["reduced"]["R2_adj"],
        "equation": mod["reduced"]["equation_coded"],
        "verification": ver,
        "bending": bend,
        "calibration": cal,
        "screened_config": screened_config,
        "standing_columns": {"Plackett-Burman": standing_columns(pb_runs),
                             "Box-Behnken": standing_columns(bbd_runs),
                             "verification": verification_columns(ver)},
    }
    return {"comparison": comp, "why": why, "head": head}


def render_markdown(s: dict, study_name: str) -> str:
    h, v = s["head"], s["head"]["verification"]
    lines = [f"# Study summary: {study_name}", "",
             *([calibration_sentence(h["calibration"]), ""] if h.get("calibration") else []),
             h["convergence"], "",
             ("Calibrated parameters after the refine stage" if h.get("calibration") else "Calibrated parameters")
             + " (actual units): " + ", ".join(f"{k} = {x:.4g}" for k, x in h["calibrated"].items()),
             "",
             f"Reduced model: R2 = {h['R2_reduced']:.3f}, adj. R2 = {h['R2_adj_reduced']:.3f}; {h['equation']}",
             "",
             f"Optimum chosen by '{h['rule']}' among {h['n_solutions']} target-hitting solutions; model predicts "
             f"{h['predicted_deg']:.2f} deg" + (" there (" + ", ".join(f"{k} = {x:.4g}" for k, x in h["optimum"].items())
                                                 + "; the refine stage starts from it)" if h.get("calibration") else "") + ".",
             "",
             f"Verification at the optimum ({v['n_repeats']} seeds): {v['simulated_mean_deg']:.2f} deg"
             + (f" +- {v['simulated_sd_deg']:.2f}" if v["simulated_sd_deg"] is not None else "")
             + f" vs target {v['target_deg']:.2f} deg: relative error {v['relative_error_percent']:.2f} %.",
             "", bending_sentence(h["bending"]),
             "", columns_sentence(h.get("standing_columns")),
             "", to_markdown(s["comparison"], "This study next to the paper's published numbers"), "", s["why"], ""]
    return "\n".join(lines)


def bending_sentence(b: dict | None) -> str:
    """One line on the bending verification (or why there is none)."""
    if not b:
        return "Bending verification: off (verification.bending.enabled is false)."
    sd = f" +- {b['sd_strength_Pa']:,.0f}" if b["sd_strength_Pa"] is not None else ""
    text = f"Bending verification ({b['n_repeats']} seeds at {b.get('setting', 'the optimum')}): strength {b['mean_strength_Pa']:,.0f}{sd} Pa"
    if b["measured_strength_Pa"] is not None:
        text += (f" vs measured {b['measured_strength_Pa']:,.0f} Pa: relative error "
                 f"{b['relative_error_percent']:.2f} %")
    if b["paper_simulated_strength_Pa"] is not None:
        text += f" (the paper simulated {b['paper_simulated_strength_Pa']:,.0f} Pa)"
    text += "; curve R2 " + (f"{b['r2_mean_curve']:.3f}" if b["r2_mean_curve"] is not None
                             else f"not computed: {b['r2_reason']}")
    return text + "."


def render_html(s: dict, study_name: str) -> str:
    h, v = s["head"], s["head"]["verification"]
    e = html.escape
    cal = "".join(f"<tr><td>{e(k)}</td><td>{x:.4g}</td></tr>" for k, x in h["calibrated"].items())
    comp = s["comparison"].fillna("").to_html(index=False, border=0, classes="cmp")
    sd = f" &plusmn; {v['simulated_sd_deg']:.2f}" if v["simulated_sd_deg"] is not None else ""
    return f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>{e(study_name)} summary</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:1em}} table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:2px 8px;text-align:left}}</style></head><body>
<h1>Study summary: {e(study_name)}</h1>
<p><b>{e(calibration_sentence(h.get("calibration")))}</b></p>
<p>{e(h.get("convergence", ""))}</p>
<h2>Calibrated parameters{" after the refine stage" if h.get("calibration") else ""} (actual units)</h2><table>{cal}</table>
<p>Chosen by <b>{e(h['rule'])}</b> among {h['n_solutions']} solutions that hit the target; model prediction
{h['predicted_deg']:.2f} deg.</p>
<h2>Fit quality</h2><p>Reduced model R&sup2; = {h['R2_reduced']:.3f}, adjusted R&sup2; = {h['R2_adj_reduced']:.3f}<br>
<code>{e(h['equation'])}</code></p>
<h2>Verification at the optimum</h2><p>{v['n_repeats']} seeds: {v['simulated_mean_deg']:.2f}{sd} deg against the measured
{v['target_deg']:.2f} deg: relative error <b>{v['relative_error_percent']:.2f} %</b>.</p>
<h2>Bending verification</h2><p>{e(bending_sentence(h.get("bending")))}</p>
<p><b>{e(columns_sentence(h.get("standing_columns")))}</b></p>
<h2>Side by side with the paper</h2>{comp}
<p>{e(s['why'])}</p></body></html>"""

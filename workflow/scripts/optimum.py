# Pick the optimum to verify (optimisation.choose): optimum.json, which the verification runs read.
import json
from pathlib import Path

import pandas as pd
from demcal.report.tables import paper_table
from demcal.rule_log import to_log
from demcal.stats.optimum import choose_optimum

smk = snakemake  # noqa: F821
to_log(smk)
factors = pd.read_csv(smk.input.factors, keep_default_na=False)
names = list(factors["factor"])
sol = pd.read_csv(smk.input.solutions)
best = choose_optimum(sol, names, smk.params.choose)
calibrated = {n: float(best[n]) for n in names}
pred_col = [c for c in sol.columns if c.startswith("predicted_")][0]
dist = ((sol[[f"coded_{n}" for n in names]] ** 2).sum(axis=1)) ** 0.5
table = sol.assign(distance_to_center=dist, chosen=(sol["rank"] == best["rank"]))
paper_table(table, smk.output.table, f"Optimum solutions for target {smk.params.target} deg "
            f"(chosen: {smk.params.choose})")
Path(smk.output.optimum).write_text(json.dumps({
    "calibrated": calibrated, "coded": {n: float(best[f"coded_{n}"]) for n in names},
    "predicted_deg": float(best[pred_col]), "desirability": float(best["desirability"]),
    "distance_to_center": float(best["distance_to_center"]), "rule": smk.params.choose,
    "n_solutions": int(len(sol)), "target_deg": float(smk.params.target),
    "note": Path(smk.input.note).read_text().strip()}, indent=2))
print(json.dumps(calibrated))

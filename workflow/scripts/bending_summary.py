# results/bending/: summary.json, runs.csv, the seeds' stress curves and the broken mats on one sheet.
import json
from pathlib import Path

import pandas as pd
from demcal.bending.compare import read_curve
from demcal.bending.figures import curves_figure, mats_sheet
from demcal.bending.summary import summarize
from demcal.design.levels import check_levels
from demcal.files import load_result
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
opt = json.loads(Path(smk.input.levels).read_text())  # the final setting (optimum or refined)
runs = []
for seed, res_path, curve_path in zip(p.seeds, smk.input.results, smk.input.curves):
    r = load_result(res_path)
    assert int(r["seed"]) == int(seed), (res_path, r["seed"], seed)
    check_levels(opt["calibrated"], r["factor_levels"], res_path)  # the mat was made at that setting
    runs.append({**r, "curve": read_curve(curve_path)})
measured = read_curve(smk.input.measured_curve) if smk.input.get("measured_curve") else None
s = summarize(runs, p.measured_peak, p.paper_simulated, measured, p.profile)
s["calibrated"] = opt["calibrated"]
s["setting"] = p.setting
s["measured_curve_csv"] = smk.input.get("measured_curve")
Path(smk.output.summary).write_text(json.dumps(s, indent=2))
pd.DataFrame([{k: r[k] for k in ("seed", "bending_strength_Pa", "peak_displacement_m", "max_compression_force_N",
                                 "springback_m", "wall_time_s")} for r in runs]).to_csv(smk.output.runs, index=False)
curves_figure(runs, s, measured, p.profile, smk.output.curves)
mats_sheet(list(smk.input.mats), smk.output.mats)
print(json.dumps(s, indent=2))

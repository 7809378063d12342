# results/verify/summary.json: mean, spread and relative error of the runs at the optimum.
import json
from pathlib import Path

import pandas as pd
from demcal.design.levels import check_levels
from demcal.files import load_result
from demcal.report.figures import verification_figure
from demcal.rule_log import to_log
from demcal.stats.verification import verification_summary

smk = snakemake  # noqa: F821
to_log(smk)
opt = json.loads(Path(smk.input.optimum).read_text())
rows = []
for seed, path in zip(smk.params.seeds, smk.input.results):
    r = load_result(path)
    assert int(r["seed"]) == int(seed), (path, r["seed"], seed)
    check_levels(opt["calibrated"], r["factor_levels"], path)
    rows.append({"seed": seed, "angle_deg": r["angle_deg"], "angle_image_deg": r["angle_image_deg"],
                 "angle_left_deg": r["angle_left_deg"], "angle_right_deg": r["angle_right_deg"],
                 "n_particles": r["n_particles"], "wall_time_s": r["wall_time_s"]})
detail = pd.DataFrame(rows)
detail.to_csv(smk.output.detail, index=False)
m = smk.params.measure
detail[["seed", m]].rename(columns={m: "repose_angle_deg"}).to_csv(smk.output.runs, index=False)
s = verification_summary(opt["calibrated"], opt["predicted_deg"], smk.params.target, list(detail[m]),
                         list(detail["seed"]), m)
Path(smk.output.summary).write_text(json.dumps(s, indent=2))
verification_figure(detail, s, m, smk.output.figure)
print(json.dumps(s, indent=2))

# results/calibrated/: the one final answer (calibration.json), the rounds table and their figure.
import json
from pathlib import Path

import pandas as pd
from demcal.calibrate.figures import rounds_figure
from demcal.calibrate.line import point_levels, round_run_files
from demcal.calibrate.summary import calibration_summary
from demcal.files import load_result
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
line = json.loads(Path(smk.input.line).read_text())
factors = pd.read_csv(smk.input.factors, keep_default_na=False)
final = json.loads(Path(smk.input.decision).read_text())
decisions = [json.loads(Path(f).read_text()) for f in smk.input.decisions]
rows = []
for d in decisions:
    files = round_run_files(d, p.seeds)
    angles = [float(load_result(f)[p.measure]) for f in files]
    rows.append({"round": d["round"], "position": d["position"], "point": d["point"], "seeds": d["n_seeds"],
                 "angles": angles, **point_levels(line, factors, d["position"])})
every_run = list(smk.input.design_runs) + list(smk.input.verify_runs) + list(smk.input.runs)
seconds = sum(float(load_result(f).get("wall_time_s") or 0.0) for f in set(every_run))
summary, table = calibration_summary(final, rows, factors, float(p.target), float(p.settings["tolerance_deg"]),
                                     n_runs=len(set(every_run)), run_seconds=seconds, profile=p.profile,
                                     refine_runs=len(set(smk.input.runs)))
Path(smk.output.calibration).write_text(json.dumps(summary, indent=2))
table.to_csv(smk.output.rounds, index=False)
# the final setting as a levels file (`--levels`): what the bending verification is made at
levels = {n: v["value"] for n, v in summary["parameters"].items()}
Path(smk.output.levels).write_text(json.dumps({"status": summary["status"], "calibrated": levels}, indent=2))
rounds_figure(table, summary, smk.output.figure)
print(json.dumps(summary, indent=2))

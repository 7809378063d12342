# The settings consistent with the measured angle, from the search's emulator: 90 % credible
# intervals, the non-identified directions, a pair plot (demcal.calibrate.posterior).
import json
from pathlib import Path

import pandas as pd
from demcal.calibrate.posterior import Response, sample_posterior, write_posterior
from demcal.calibrate.sequential import fit_emulator
from demcal.calibrate.sequential_files import bounds_of, history_of
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
names, bounds = bounds_of(pd.read_csv(smk.input.factors, keep_default_na=False))
final = json.loads(Path(smk.input.final).read_text())
decisions = [json.loads(Path(f).read_text()) for f in smk.input.decisions] + [final]
history = history_of(decisions, names, p.measure)
seed = int(p.settings["seed"]) + int(final["round"])
em = fit_emulator(history, bounds, seed)
sd = p.settings.get("target_sd_deg")
source = "calibration.sequential.target_sd_deg" if sd else "calibration.tolerance_deg / 2"
sd = float(sd) if sd else float(p.tolerance) / 2
post = sample_posterior([Response(p.measure, em, float(p.target), sd, runs=None, unit="deg")], names, bounds, seed=seed)
summary = write_posterior(post, Path(smk.output.json).parent, extra={
    "response": p.measure, "measured": float(p.target), "measured_sd": sd, "measured_sd_source": source,
    "runs": len(history), "emulator_seed": seed,
    "note": "from the search's runs only (one fresh seed each); the refine stage's runs share seeds and are left out"})
print(json.dumps(summary, indent=2))

# The settings consistent with the measured angle, from the search's emulator: 90 % credible
# intervals, the non-identified directions, a pair plot (demcal.calibrate.posterior).
import json
from pathlib import Path

from demcal.calibrate.multifidelity import CoKriging
from demcal.calibrate.posterior import Response, sample_posterior, write_posterior
from demcal.calibrate.sequential import fit_emulator, history_arrays
from demcal.calibrate.sequential_files import load_search
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
names, bounds, final, decisions, history, cheap = load_search(smk.input.factors, smk.input.final,
                                                              smk.input.decisions, p.measure)
settings = p.calibration["sequential"]
seed = int(settings["seed"]) + int(final["round"])
if cheap:  # the two-level emulator the search stopped on
    em = CoKriging(seed=seed).fit(*history_arrays(cheap, bounds), *history_arrays(history, bounds))
else:
    em = fit_emulator(history, bounds, seed)
sd = settings.get("target_sd_deg")
source = "calibration.sequential.target_sd_deg" if sd else "calibration.tolerance_deg / 2"
sd = float(sd) if sd else float(p.tolerance) / 2
post = sample_posterior([Response(p.measure, em, float(p.target), sd, runs=None, unit="deg")], names, bounds, seed=seed)
summary = write_posterior(post, Path(smk.output.json).parent, extra={
    "response": p.measure, "measured": float(p.target), "measured_sd": sd, "measured_sd_source": source,
    "runs": len(history), "cheap_runs": len(cheap), "emulator_seed": seed, "emulator": type(em).__name__,
    "note": "from the search's runs only (one fresh seed each); the refine stage's runs share seeds and are left out"})
print(json.dumps(summary, indent=2))

# The settings consistent with the measured angle, from the search's emulator: 90 % credible
# intervals, the non-identified directions, a pair plot (demcal.calibrate.posterior). With
# calibration.posterior.bending enabled this is the angle's alone (results/sequential/posterior_angle/),
# the joint one is sequential_posterior_joint.py's.
import json
from pathlib import Path

from demcal.calibrate.posterior import sample_posterior, write_posterior
from demcal.calibrate.posterior_inputs import angle_response
from demcal.calibrate.sequential_files import load_search
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
names, bounds, final, decisions, history, cheap = load_search(smk.input.factors, smk.input.final,
                                                              smk.input.decisions, p.measure)
angle, facts = angle_response(p.calibration, p.measure, p.target, p.tolerance, history, cheap, bounds, final["round"])
post = sample_posterior([angle], names, bounds, seed=facts["emulator_seed"])
summary = write_posterior(post, Path(smk.output.json).parent, extra=facts)
print(json.dumps(summary, indent=2))

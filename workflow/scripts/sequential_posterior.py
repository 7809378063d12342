# The settings consistent with the measured angle, from the search's emulator: 90 % credible
# intervals, the non-identified directions, a pair plot (demcal.calibrate.posterior). With
# calibration.posterior.bending enabled this is the angle's alone (results/sequential/posterior_angle/),
# the joint one is sequential_posterior_joint.py's.
import json
from pathlib import Path

from demcal.calibrate.posterior import sample_posterior, write_posterior
from demcal.calibrate.posterior_inputs import search_angle
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
names, bounds, angle, facts = search_angle(smk.input, smk.params)
post = sample_posterior([angle], names, bounds, seed=facts["emulator_seed"])
summary = write_posterior(post, Path(smk.output.json).parent, extra=facts)
print(json.dumps(summary, indent=2))

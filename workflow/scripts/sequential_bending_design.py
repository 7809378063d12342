# Where the bending runs of the posterior's second response go: settings spread over the angle's
# posterior (demcal.calibrate.posterior_inputs), one levels file per setting.
import json
from pathlib import Path

import numpy as np
import pandas as pd

from demcal.calibrate.posterior_inputs import bending_seeds, spread_settings
from demcal.calibrate.sequential import to_actual, to_coded
from demcal.calibrate.sequential_files import bounds_of
from demcal.design.levels import run_level
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
names, bounds = bounds_of(pd.read_csv(smk.input.factors))
sample = pd.read_csv(smk.input.sample)[names].to_numpy(float)
settings = smk.params.settings
points = to_actual(spread_settings(to_coded(sample, bounds), int(settings["settings"])), bounds)
seeds = bending_seeds(settings, len(points))
for out, point, s in zip(smk.output.levels, points, seeds):
    levels = {n: run_level(v) for n, v in zip(names, point)}
    Path(out).write_text(json.dumps({"seeds": s, "calibrated": levels}, indent=2))
    print(out, levels, s)

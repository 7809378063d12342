# The refinement line: the optimum and the reduced model's steepest direction there (coded units).
import json
from pathlib import Path

import pandas as pd
from demcal.calibrate.line import refinement_line
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
line = refinement_line(json.loads(Path(smk.input.models).read_text()), json.loads(Path(smk.input.optimum).read_text()),
                       pd.read_csv(smk.input.factors, keep_default_na=False))
Path(smk.output[0]).write_text(json.dumps(line, indent=2))
print(json.dumps(line))

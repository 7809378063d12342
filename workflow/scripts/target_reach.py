# Before the Box-Behnken design is spent: can its box reach the target? (demcal.calibrate.reach)
import json
from pathlib import Path

import pandas as pd
from demcal.calibrate.reach import screen_reach
from demcal.errors import UserError
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
r = screen_reach(smk.config, pd.read_csv(smk.input.runs), pd.read_csv(smk.input.factors, keep_default_na=False),
                 p.names, float(p.target), p.response, p.profile)
print(json.dumps(r, indent=2))
if r["checked"] and not r["reachable"]:
    raise UserError(r["reason"])  # no output: the study stops here, before the design
Path(smk.output[0]).write_text(json.dumps(r, indent=2))

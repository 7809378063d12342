# The levels of one point on the refinement line, as the file a run reads (`--levels`).
import json
from pathlib import Path

import pandas as pd
from demcal.calibrate.line import point_levels, position_of
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
line = json.loads(Path(smk.input.line).read_text())
pid = smk.wildcards.point
position = position_of(pid)
levels = point_levels(line, pd.read_csv(smk.input.factors, keep_default_na=False), position)
Path(smk.output[0]).write_text(json.dumps({"position": position, "calibrated": levels}, indent=2))
print(pid, levels)

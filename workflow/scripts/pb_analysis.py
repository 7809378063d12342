# Screening significance (the reanalysis' PB part), paper Table 3, and the factors with p < threshold.
import json
from pathlib import Path

import pandas as pd
from demcal.design.factors import in_config_order
from demcal.report.tables import paper_table
from demcal.rule_log import to_log
from demcal.stats.reanalysis import reanalyze

smk = snakemake  # noqa: F821
to_log(smk)
cfg = smk.config
out = Path(smk.output.significance).parent
reanalyze(pb_runs=smk.input.runs, pb_factors=smk.input.factors, out_dir=out, response=smk.params.response)
sig = pd.read_csv(smk.output.significance)
paper_table(sig, smk.output.table3, "Table 3. Significance of the Plackett-Burman factors")
thr = float(cfg["screening"]["p_threshold"])
below = in_config_order(cfg, sig.loc[sig["p"] < thr, "factor"])
from_screening = cfg["response_surface"]["from_screening"]
Path(smk.output.selected).write_text(json.dumps(
    {"p_threshold": thr, "significant": below,
     "response_surface_factors": below if from_screening else cfg["response_surface"]["factors"],
     "source": "screening" if from_screening else "config"}, indent=2))
print(sig.to_string())

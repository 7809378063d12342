# Screening significance (reanalyze's PB part), paper Table 3, and the factors with p < threshold.
import sys; sys.path.insert(0, __import__("os").path.dirname(__file__))  # noqa: E702
import json
from pathlib import Path

import pandas as pd
from _log import to_log
from demcal import workflow_design as wd
from demcal.reanalyze import reanalyze
from demcal.workflow_tables import paper_table

smk = snakemake  # noqa: F821
to_log(smk)
out = Path(smk.output.significance).parent
reanalyze(pb_runs=smk.input.runs, pb_factors=smk.input.factors, out_dir=out, response=smk.params.response)
sig = pd.read_csv(smk.output.significance)
paper_table(sig, smk.output.table3, "Table 3. Significance of the Plackett-Burman factors")
thr = float(smk.config["screening"]["p_threshold"])
below = sorted(sig.loc[sig["p"] < thr, "factor"], key=wd.factor_key)
Path(smk.output.selected).write_text(json.dumps(
    {"p_threshold": thr, "significant": below,
     "response_surface_factors": (below if smk.config["response_surface"]["from_screening"]
                                  else smk.config["response_surface"]["factors"]),
     "source": "screening" if smk.config["response_surface"]["from_screening"] else "config"}, indent=2))
print(sig.to_string())

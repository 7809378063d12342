# Run table (tests/data/paper/table2_pb_runs.csv layout) + details, and the paper-style table.
import sys; sys.path.insert(0, __import__("os").path.dirname(__file__))  # noqa: E702
from pathlib import Path

import pandas as pd
from _log import to_log
from demcal.workflow_tables import collect_runs, paper_table

smk = snakemake  # noqa: F821
to_log(smk)
design = pd.read_csv(smk.input.design, dtype={"run": str})
factors = pd.read_csv(smk.input.factors, keep_default_na=False)
results = {Path(p).parent.name: p for p in smk.input.results}
runs, detail = collect_runs(design, factors, results, smk.params.measure, smk.params.response)
runs.to_csv(smk.output.runs, index=False)
detail.to_csv(smk.output.detail, index=False)
if smk.params.stage == "pb":
    paper_table(runs, smk.output.table2, "Table 2. Plackett-Burman design and simulated angle of repose (deg)")
else:
    paper_table(runs, smk.output.table5, "Table 5. Box-Behnken design and simulated angle of repose (deg)")
print(f"{len(runs)} runs collected; mean {runs[smk.params.response].mean():.3f} deg")

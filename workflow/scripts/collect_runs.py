# Run table (config/paper/table2_pb_runs.csv layout) + details, and the paper-style table.
from pathlib import Path

import pandas as pd
from demcal.design.run_table import collect_runs, read_design
from demcal.report.tables import paper_table
from demcal.rule_log import to_log

TITLES = {"pb": "Table 2. Plackett-Burman design and simulated angle of repose (deg)",
          "bbd": "Table 5. Box-Behnken design and simulated angle of repose (deg)"}

smk = snakemake  # noqa: F821
to_log(smk)
design = read_design(smk.input.design)
factors = pd.read_csv(smk.input.factors, keep_default_na=False)
results = {Path(p).parent.name: p for p in smk.input.results}
runs, detail = collect_runs(design, factors, results, smk.params.measure, smk.params.response)
runs.to_csv(smk.output.runs, index=False)
detail.to_csv(smk.output.detail, index=False)
paper_table(runs, smk.output.table, TITLES[smk.params.stage])
print(f"{len(runs)} runs collected; mean {runs[smk.params.response].mean():.3f} deg")

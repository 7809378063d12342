# The end of the sequential search: the refine stage's line (the emulator's best setting and its
# steepest direction there), the runs table, the summary and the search figure.
import json
from pathlib import Path

import pandas as pd
from demcal.calibrate.sequential_files import bounds_of, history_of, rounds_table, search_figure, search_summary
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
names, bounds = bounds_of(pd.read_csv(smk.input.factors, keep_default_na=False))
final = json.loads(Path(smk.input.final).read_text())
decisions = [json.loads(Path(f).read_text()) for f in smk.input.decisions] + [final]
history = history_of(decisions, names, p.measure)
line = {"factors": names, **final["line"], "source": "sequential", "decision": smk.input.final}
Path(smk.output.line).write_text(json.dumps(line, indent=2))
summary = search_summary(final, decisions, history, names, bounds, float(p.threshold))
Path(smk.output.summary).write_text(json.dumps(summary, indent=2))
table = rounds_table(history, names, p.measure)
table.to_csv(smk.output.table, index=False)
search_figure(table, summary, p.measure, float(p.target), float(p.tolerance), smk.output.figure)
print(json.dumps(summary, indent=2))

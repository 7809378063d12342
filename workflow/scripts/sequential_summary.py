# The end of the sequential search: the refine stage's line (the emulator's best setting and its
# steepest direction there), the runs table, the summary and the search figure.
import json
from pathlib import Path

from demcal.calibrate.sequential_files import load_search, rounds_table, search_figure, search_summary
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
names, bounds, final, decisions, history, cheap = load_search(smk.input.factors, smk.input.final,
                                                              smk.input.decisions, p.measure)
line = {"factors": names, **final["line"], "source": "sequential", "decision": smk.input.final}
Path(smk.output.line).write_text(json.dumps(line, indent=2))
summary = search_summary(final, decisions, history, names, bounds, float(p.threshold))
if cheap:
    summary["cheap_runs"] = len(cheap)
    summary["rho"] = (final.get("assessment") or {}).get("rho")
Path(smk.output.summary).write_text(json.dumps(summary, indent=2))
table = rounds_table(history, names, p.measure, cheap)
table.to_csv(smk.output.table, index=False)
search_figure(table, summary, p.measure, float(p.target), float(p.tolerance), smk.output.figure)
print(json.dumps(summary, indent=2))

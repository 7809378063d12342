# One decision of the sequential search: from the runs of the rounds so far, the next batch to
# simulate, or the hand-over of the emulator's best setting to the refine stage.
import json
from pathlib import Path

import pandas as pd
from demcal.calibrate.sequential import decide
from demcal.calibrate.sequential_files import bounds_of, fidelities_of, history_of, settings_of, write_decision
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
names, bounds = bounds_of(pd.read_csv(smk.input.factors, keep_default_na=False))
decisions = [json.loads(Path(f).read_text()) for f in smk.input.decisions]
history = history_of(decisions, names, p.measure)
fidelities = fidelities_of(p.calibration, len(names))
cheap = history_of(decisions, names, p.measure, fidelity="cheap") if fidelities else None
out = decide(history, int(smk.wildcards.round), bounds, float(p.target), float(p.tolerance),
             settings_of(p.calibration["sequential"]), cheap_history=cheap, fidelities=fidelities)
out["factors"] = names
write_decision(out, smk.output[0])
print(json.dumps(out, indent=2))

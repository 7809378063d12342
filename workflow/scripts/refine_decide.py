# One decision of the refinement rule: from the rounds so far, what to simulate next, or stop.
import json
from pathlib import Path

from demcal.calibrate.refine_round import next_decision
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
out = next_decision(json.loads(Path(smk.input.line).read_text()), p.settings, p.target, p.seeds, p.measure,
                    list(smk.input.decisions))
Path(smk.output[0]).write_text(json.dumps(out, indent=2))
print(json.dumps(out, indent=2))

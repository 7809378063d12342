# One decision of the refinement rule: from the rounds so far, what to simulate next, or stop.
import json
from pathlib import Path

from demcal.calibrate.line import point_id, round_run_files
from demcal.calibrate.refine import Round, RefinementRule
from demcal.files import load_result
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p, cfg = smk.params, smk.params.settings
line = json.loads(Path(smk.input.line).read_text())
rule = RefinementRule(start=line["start"], direction=line["direction"], model_slope=line["model_slope"],
                      target=float(p.target), tolerance=float(cfg["tolerance_deg"]), max_runs=int(cfg["max_runs"]),
                      first_seeds=int(cfg["first_seeds"]), max_seeds=int(cfg["max_seeds"]))
rounds = []
for path in smk.input.decisions:
    d = json.loads(Path(path).read_text())
    files = round_run_files(d, p.seeds)
    rounds.append(Round(d["position"], [float(load_result(f)[p.measure]) for f in files],
                        list(map(float, rule.setting(d["position"])))))
dec = rule.decide(rounds)
position = round(dec.position, 6)  # as its point id says: the levels its runs get
out = {"round": len(rounds), "action": dec.action, "position": position, "point": point_id(position),
       "n_seeds": dec.n_seeds, "reason": dec.reason, "runs_used": rule.runs_used(rounds),
       "rounds": [{"position": r.position, "n": r.n, "mean_deg": r.mean, "half_width_deg": r.half_width}
                  for r in rounds]}
Path(smk.output[0]).write_text(json.dumps(out, indent=2))
print(json.dumps(out, indent=2))

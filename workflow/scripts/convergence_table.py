# results/convergence/: per-run rows, the shift table, verdicts, and a figure of mean +- sd.
import json
from pathlib import Path

import pandas as pd
from demcal import convergence as conv
from demcal.convergence.figures import convergence_figure
from demcal.files import load_result
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
rows = []
for path in smk.input.results:
    profile, variant, seed = Path(path).parts[-4:-1]
    r = load_result(path)
    assert int(r["seed"]) == int(seed) and r["profile"] == profile, path
    knobs = smk.params.variants[profile][variant]
    rows.append({"profile": profile, "variant": variant, "knob": next(iter(knobs), ""),
                 "knob_value": next(iter(knobs.values()), float("nan")),
                 "seed": int(seed), "angle_deg": r[smk.params.measure], "angle_image_deg": r["angle_image_deg"],
                 "angle_section_deg": r.get("angle_section_deg"), "n_particles": r["n_particles"],
                 "simulated_time_s": r["simulated_time_s"], "wall_time_s": r["wall_time_s"]})
runs = pd.DataFrame(rows)
runs.to_csv(smk.output.runs, index=False)
table = conv.convergence_table(runs, smk.params.tolerance)
verdicts = conv.profile_verdicts(table)
ladders = conv.ladder_table(runs, smk.params.base_settings, smk.params.tolerance)
table.to_csv(smk.output.table, index=False)
ladders.to_csv(smk.output.ladders, index=False)
Path(smk.output.markdown).write_text(conv.to_markdown(table, verdicts, smk.params.tolerance)
                                     + conv.ladder_markdown(ladders, smk.params.tolerance))
Path(smk.output.summary).write_text(json.dumps(
    {"measure": smk.params.measure, "tolerance_deg": smk.params.tolerance, "verdicts": verdicts,
     "rows": json.loads(table.to_json(orient="records")),
     "ladders": json.loads(ladders.to_json(orient="records"))}, indent=2))
convergence_figure(table, runs, smk.params.measure, smk.output.figure)

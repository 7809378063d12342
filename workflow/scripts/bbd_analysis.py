# Full and reduced quadratic models, ANOVA (paper Tables 6, 7), diagnostics, surfaces, optimisation.
import shutil
from pathlib import Path

import pandas as pd
from demcal.report.tables import paper_table
from demcal.rule_log import to_log
from demcal.stats.reanalysis import reanalyze

smk = snakemake  # noqa: F821
to_log(smk)
out = Path(smk.output.models).parent
p = smk.params
res = reanalyze(bbd_runs=smk.input.runs, bbd_factors=smk.input.factors, drop=p.drop, target=p.target,
                out_dir=out, response=p.response, alpha=p.alpha, target_half_width=p.half_width,
                n_starts=p.starts, seed=p.seed)
# response surfaces: one folder (their number depends on the model); optimum files: results/optimum/
surf = Path(smk.output.surfaces)
surf.mkdir(parents=True, exist_ok=True)
for f in out.glob("bbd_reduced_surface_*.png"):
    shutil.move(str(f), surf / f.name)
opt = Path(smk.output.solutions).parent
opt.mkdir(parents=True, exist_ok=True)
for name in ("optimum_solutions.csv", "optimum_note.txt", "optimum_solutions.png"):
    if (out / name).exists():
        shutil.move(str(out / name), opt / name)
paper_table(pd.read_csv(smk.output.anova_full), smk.output.table6, "Table 6. ANOVA of the full quadratic model")
paper_table(pd.read_csv(smk.output.anova_reduced), smk.output.table7, "Table 7. ANOVA of the reduced model")
print(res["reduced"].anova.to_string())

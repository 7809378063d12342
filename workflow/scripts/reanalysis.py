# The statistics on existing run tables (default: the paper's Tables 1, 2, 4, 5).
from pathlib import Path

from demcal.rule_log import to_log
from demcal.stats.reanalysis import reanalyze

smk = snakemake  # noqa: F821
to_log(smk)
res = reanalyze(pb_runs=smk.input.pb_runs, pb_factors=smk.input.pb_factors, bbd_runs=smk.input.bbd_runs,
                bbd_factors=smk.input.bbd_factors, drop=smk.params.drop, target=smk.params.target,
                out_dir=Path(smk.output.significance).parent, response=smk.params.response)
for f in res["files"]:
    print(f)

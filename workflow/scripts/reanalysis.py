# demcal.reanalyze on existing run tables (default: the paper's Tables 1, 2, 4, 5).
import sys; sys.path.insert(0, __import__("os").path.dirname(__file__))  # noqa: E702
from pathlib import Path

from _log import to_log
from demcal.reanalyze import reanalyze

smk = snakemake  # noqa: F821
to_log(smk)
res = reanalyze(pb_runs=smk.input.pb_runs, pb_factors=smk.input.pb_factors, bbd_runs=smk.input.bbd_runs,
                bbd_factors=smk.input.bbd_factors, drop=smk.params.drop, target=smk.params.target,
                out_dir=Path(smk.output.significance).parent, response=smk.params.response)
for f in res["files"]:
    print(f)

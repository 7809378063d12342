# Every run's pile image (front view with its fitted flank lines) on one sheet, labelled.
from pathlib import Path

import pandas as pd
from demcal.report.figures import pile_montage
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
pile_montage(pd.read_csv(smk.input.detail), Path(smk.input.detail).parent, smk.params.measure, smk.output[0])

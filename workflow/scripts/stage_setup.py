# Factor table (paper Table 1 / Table 4 layout) and design (run, seed, coded, actual) of a stage.
import sys; sys.path.insert(0, __import__("os").path.dirname(__file__))  # noqa: E702
from _log import to_log
from demcal import workflow_design as wd

smk = snakemake  # noqa: F821
to_log(smk)
cfg, stage, names = smk.config, smk.params.stage, list(smk.params.names)
factors, design = wd.stage_tables(cfg, stage, names)
factors.to_csv(smk.output.factors, index=False)
design.to_csv(smk.output.design, index=False)
print(f"{stage}: {len(design)} runs on {names}")

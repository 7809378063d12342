# Factor table (paper Table 1 / Table 4 layout) and design (run, seed, coded, run levels) of a stage.
from demcal.design.run_table import stage_tables
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
stage, names = smk.params.stage, list(smk.params.names)
factors, design = stage_tables(smk.config, stage, names)
factors.to_csv(smk.output.factors, index=False)
design.to_csv(smk.output.design, index=False)
print(f"{stage}: {len(design)} runs on {names}")

# Factor table (paper Table 1 / Table 4 layout) and design (run, seed, coded, actual) of a stage.
import sys; sys.path.insert(0, __import__("os").path.dirname(__file__))  # noqa: E702
from _log import to_log
from demcal import workflow_design as wd

smk = snakemake  # noqa: F821
to_log(smk)
cfg, stage, names = smk.config, smk.params.stage, list(smk.params.names)
ft = wd.factor_table(cfg, names, stage)
cols = ["factor", "parameter", "pair", "low", "high", "unit"] if stage == "pb" else \
    ["factor", "parameter", "pair", "low", "center", "high", "unit"]
ft[cols].to_csv(smk.output.factors, index=False)
design = wd.pb_design(cfg) if stage == "pb" else wd.bbd_design(cfg, names)
act = wd.actual_levels(cfg, design, names, stage)
out = design.copy()
for n in names:
    out[f"{n}_actual"] = act[n]
out.to_csv(smk.output.design, index=False)
print(f"{stage}: {len(design)} runs on {names}")

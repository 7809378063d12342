# The report's study summary (HTML + Markdown) and the comparison table with the paper.
from pathlib import Path

from demcal.report import summary as rs
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
i, p = smk.input, smk.params
s = rs.build(i.pb, i.models, i.optimum, i.verify, p.paper_dir, p.profile, smk.config["study"]["measure"],
             p.response_surface.get("factors"), anova_full=i.anova_full, anova_reduced=i.anova_reduced,
             bending=i.get("bending"), pb_runs=i.pb_runs, bbd_runs=i.bbd_runs,
             calibration=i.get("calibration"), profile_knobs=smk.config["profiles"].get(p.profile))
s["comparison"].to_csv(smk.output.comparison, index=False)
Path(smk.output.md).write_text(rs.render_markdown(s, p.study["name"]))
Path(smk.output.html).write_text(rs.render_html(s, p.study["name"]))

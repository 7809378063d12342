# demcal: DEM parameter calibration of the reference paper (PB screen -> Box-Behnken -> optimum
# -> verification by repose angle and mat bending), YADE runs driven by `demcal repose` / `demcal bending`.
#   snakemake -j2                                   the default study (config/config.yaml)
#   snakemake -j2 --configfile config/tiny.yaml     the CI-sized study
#   snakemake -j2 reanalysis                        the paper's own tables, no simulation
#   snakemake -j2 --config calibration='{method: sequential}'   the sequential calibration instead of PB -> BBD
#   snakemake -j2 diagnose                          the mismatch diagnosis of config diagnosis.recordings
#   snakemake --report results/report.html          self-contained offline report
from snakemake.utils import min_version

min_version("9.0")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/screening.smk"
include: "workflow/rules/response_surface.smk"
include: "workflow/rules/optimum.smk"
include: "workflow/rules/verify.smk"
include: "workflow/rules/bending.smk"
include: "workflow/rules/reanalysis.smk"
include: "workflow/rules/convergence.smk"
include: "workflow/rules/sequential.smk"  # calibration.method: sequential (before refine: it writes the line)
include: "workflow/rules/refine.smk"
include: "workflow/rules/diagnose.smk"
include: "workflow/rules/simulation.smk"  # every YADE run: one rule template, after the stages it serves
include: "workflow/rules/report.smk"


localrules: all, pb_setup, pb_collect, pb_analysis, target_reach, bbd_setup, bbd_collect, bbd_analysis, optimum, verify_summary, bending_summary, piles, study_summary, reanalysis, convergence, conv_table, refine_levels, refine_decide, calibration, seq_factors, seq_decide, seq_levels, seq_posterior


# what calibrates: the paper's path (PB -> BBD -> optimum -> verification, with the study summary)
# or the sequential search (its runs, figure and the posterior); the refine stage ends both
PAPER_PATH_TARGETS = [
    "results/pb/runs.csv",
    "results/pb/pb_significance.csv",
    "results/bbd/runs.csv",
    "results/bbd/bbd_models.json",
    "results/optimum/optimum.json",
    "results/verify/summary.json",
    "results/verify/verification.png",
    "results/pb/piles.png",
    "results/bbd/piles.png",
    "results/verify/piles.png",
    "results/summary.html",
]
SEQUENTIAL_TARGETS = [
    "results/sequential/summary.json",
    "results/sequential/search.png",
    "results/calibrated/posterior.json",
]


rule all:
    input:
        SEQUENTIAL_TARGETS if SEQUENTIAL else PAPER_PATH_TARGETS,
        "results/reanalysis/pb_significance.csv",
        BENDING_TARGETS,
        REFINE_TARGETS,
        DIAGNOSIS_TARGETS,

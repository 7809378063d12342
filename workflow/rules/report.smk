# Study summary for the report: calibrated parameters, fit quality, verification errors (repose;
# bending when verification.bending.enabled) and the side-by-side with the paper's published numbers.


rule study_summary:
    input:
        pb="results/pb/pb_significance.csv",
        models="results/bbd/bbd_models.json",
        anova_full="results/bbd/bbd_anova_full.csv",
        anova_reduced="results/bbd/bbd_anova_reduced.csv",
        optimum="results/optimum/optimum.json",
        verify="results/verify/summary.json",
        pb_runs="results/pb/runs_detail.csv",
        bbd_runs="results/bbd/runs_detail.csv",
        **({"bending": "results/bending/summary.json"} if BENDING_ON else {}),
        **({"calibration": "results/calibrated/calibration.json"} if REFINE_ON else {}),
    output:
        html=report("results/summary.html", caption="../report/summary.rst", category="1. Study summary"),
        comparison="results/comparison_with_paper.csv",
        md="results/summary.md",
    params:
        paper_dir=str(from_root(config["paper"]["dir"])) if config["paper"].get("dir") else None,
        study=config["study"],
        profile=PROFILE,
        screening=config["screening"],
        response_surface=config["response_surface"],
    log:
        "logs/summary.log",
    script:
        "../scripts/study_summary.py"

# `snakemake reanalysis`: the statistics on run tables you already have (default: the paper's).


rule reanalysis:
    input:
        pb_runs=str(from_root(config["reanalysis"]["pb_runs"])),
        pb_factors=str(from_root(config["reanalysis"]["pb_factors"])),
        bbd_runs=str(from_root(config["reanalysis"]["bbd_runs"])),
        bbd_factors=str(from_root(config["reanalysis"]["bbd_factors"])),
    output:
        significance=report("results/reanalysis/pb_significance.csv", caption="../report/reanalysis.rst", category="7. Reanalysis of the paper's tables"),
        pareto=report("results/reanalysis/pb_pareto.png", caption="../report/reanalysis.rst", category="7. Reanalysis of the paper's tables"),
        models="results/reanalysis/bbd_models.json",
        anova_full=report("results/reanalysis/bbd_anova_full.csv", caption="../report/reanalysis.rst", category="7. Reanalysis of the paper's tables"),
        anova_reduced=report("results/reanalysis/bbd_anova_reduced.csv", caption="../report/reanalysis.rst", category="7. Reanalysis of the paper's tables"),
        solutions=report("results/reanalysis/optimum_solutions.csv", caption="../report/reanalysis.rst", category="7. Reanalysis of the paper's tables"),
    params:
        drop=config["reanalysis"]["drop"],
        target=config["reanalysis"]["target_deg"],
        response=RESPONSE,
    log:
        "logs/reanalysis/reanalysis.log",
    script:
        "../scripts/reanalysis.py"

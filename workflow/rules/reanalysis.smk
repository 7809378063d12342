# `snakemake reanalysis`: the statistics on run tables you already have (default: the paper's).


rule reanalysis:
    input:
        pb_runs=path_from_root(config["reanalysis"]["pb_runs"]),
        pb_factors=path_from_root(config["reanalysis"]["pb_factors"]),
        bbd_runs=path_from_root(config["reanalysis"]["bbd_runs"]),
        bbd_factors=path_from_root(config["reanalysis"]["bbd_factors"]),
    output:
        significance="results/reanalysis/pb_significance.csv",
        models="results/reanalysis/bbd_models.json",
        anova_full="results/reanalysis/bbd_anova_full.csv",
        anova_reduced="results/reanalysis/bbd_anova_reduced.csv",
        solutions="results/reanalysis/optimum_solutions.csv",
    params:
        drop=config["reanalysis"]["drop"],
        target=config["reanalysis"]["target_deg"],
        response=RESPONSE,
    log:
        "logs/reanalysis/reanalysis.log",
    script:
        "../scripts/reanalysis.py"
